// `slidewave info FILE`: each known format has a summarizer; the first that recognises the
// file describes it. To add a format (mesh, HDF5 results, GeoTIFF), write a function
// `std::optional<FileSummary> summarize_xxx(const std::filesystem::path&)` in its own
// cli/info_xxx.cpp, declare it here and add it to the list in cli/cmd_info.cpp.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace slidewave::cli {

struct FileSummary {
  std::string format;               // e.g. "slidewave case file"
  nlohmann::ordered_json details;   // an object; printed as indented "key: value" lines
};

// std::nullopt: not this format (let the next summarizer try). Throw formats::InputError
// for a file of this format that is unreadable or invalid.
std::optional<FileSummary> summarize_case_file(const std::filesystem::path& file);
std::optional<FileSummary> summarize_json(const std::filesystem::path& file);

// The text rendering of a summary (what `info` prints without --json).
std::string render_text(const std::filesystem::path& file, const FileSummary& summary);

}  // namespace slidewave::cli
