// `slidewave prep`: the case's inputs -> build/mesh.msh, build/georef.json (real terrain),
// build/prep_report.json, build/manifest.json (what it was made from: formats/prep_manifest.hpp),
// and a readable summary for the terminal.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "formats/atomic_file.hpp"
#include "formats/case_config.hpp"
#include "formats/errors.hpp"

namespace slidewave::preproc {

struct PrepOutcome {
  std::filesystem::path mesh;     // build/mesh.msh
  std::filesystem::path report;   // build/prep_report.json
  std::string summary;            // multi-line text for the terminal
};

// Every problem with the case's prep inputs that can be found quickly (no meshing): rasters,
// CRS, AOI, reservoir, dam, .geo. Empty when prep can start. `slidewave validate` shows them.
std::vector<formats::Diagnostic> check_prep_inputs(const formats::CaseConfig& config);

// Runs prep. Throws formats::InputError (exit 3) before any long work when the inputs are
// invalid, std::runtime_error (exit 1) when meshing fails.
// Existing outputs are replaced only with Overwrite::allow (checked before any work).
PrepOutcome run_prep(const formats::CaseConfig& config, formats::Overwrite overwrite);

// The folder prep writes to: <case_dir>/build.
std::filesystem::path build_dir(const formats::CaseConfig& config);

}  // namespace slidewave::preproc
