// Real-terrain prep: checks, rasters, georeference, meshing and the report.
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/case_config.hpp"
#include "formats/errors.hpp"

namespace slidewave::preproc {

// Every input problem of a [terrain] case (reads the rasters, no meshing).
std::vector<formats::Diagnostic> check_terrain_inputs(const formats::CaseConfig& config);

// Writes `msh` and `georef`; returns the report (volumes, mesh, elevation error, CRS, AOI).
// Throws InputError when the inputs are invalid.
nlohmann::ordered_json prepare_terrain_mesh(const formats::CaseConfig& config, const std::filesystem::path& msh,
                                            const std::filesystem::path& georef, formats::Overwrite overwrite);

}  // namespace slidewave::preproc
