// slidewave prep: case.toml -> build/mesh.msh, build/georef.json, build/prep_report.json.
// The work is in preproc/ (prep.hpp); this file maps it onto the command line.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"
#include "formats/atomic_file.hpp"
#include "postproc/run_setup.hpp"
#include "preproc/prep.hpp"

namespace slidewave::cli {

int cmd_prep(const formats::CaseConfig& config, const GlobalOptions& options) {
  // Input problems are thrown as formats::InputError (exit 3) before any meshing starts.
  spdlog::info("prep: {}", config.case_file.string());
  const auto outcome = preproc::run_prep(config, options.overwrite ? formats::Overwrite::allow : formats::Overwrite::forbid);
  fmt::print("{}", outcome.summary);
  spdlog::info("prep: wrote {} and {}", outcome.mesh.string(), outcome.report.string());
  return 0;
}

std::vector<formats::Diagnostic> check_inputs(const formats::CaseConfig& config) {
  auto problems = preproc::check_prep_inputs(config);
  // Probes and sections against the DEM (outside the domain, below the terrain, other CRS).
  for (auto& p : postproc::check_monitor_inputs(config, std::nullopt)) problems.push_back(std::move(p));
  return problems;
}

}  // namespace slidewave::cli
