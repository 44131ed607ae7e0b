// Compatibility names for code written against post's interim georef.json reader: the
// georeference is formats::Georef (formats/georef.hpp, written by prep). New code should use
// formats:: directly.
#pragma once

#include <filesystem>

#include "formats/georef.hpp"

namespace slidewave::postproc {

using Georef = formats::Georef;

inline Georef read_georef(const std::filesystem::path& path) { return formats::read_georef(path); }

}  // namespace slidewave::postproc
