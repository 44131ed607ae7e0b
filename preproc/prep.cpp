#include "preproc/prep.hpp"

#include <fmt/format.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "formats/prep_manifest.hpp"
#include "preproc/lab_mesh.hpp"
#include "preproc/prep_report.hpp"
#include "preproc/terrain_prep.hpp"

namespace slidewave::preproc {

std::filesystem::path build_dir(const formats::CaseConfig& config) { return config.case_dir / "build"; }

std::vector<formats::Diagnostic> check_prep_inputs(const formats::CaseConfig& config) {
  std::vector<formats::Diagnostic> problems;
  if (config.geometry) {
    if (!std::filesystem::is_regular_file(config.geometry->geo))
      problems.push_back({config.geometry->geo, 0, "geometry.geo", "file not found"});
    if (config.geometry->dimension != 2 && config.geometry->dimension != 3)
      problems.push_back({config.case_file, 0, "geometry.dimension",
                          fmt::format("must be 2 or 3 (got {})", config.geometry->dimension)});
    return problems;
  }
  if (!config.terrain) {
    problems.push_back({config.case_file, 0, "terrain",
                        "prep needs either [terrain] (DEM and failure surface) or [geometry] (a .geo file)"});
    return problems;
  }
  return check_terrain_inputs(config);
}

PrepOutcome run_prep(const formats::CaseConfig& config, formats::Overwrite overwrite) {
  const auto start = std::chrono::steady_clock::now();
  if (auto problems = check_prep_inputs(config); !problems.empty()) throw formats::InputError(std::move(problems));

  const auto out_dir = build_dir(config);
  PrepOutcome outcome{out_dir / "mesh.msh", out_dir / "prep_report.json", {}};
  const auto georef = out_dir / "georef.json";
  const auto manifest_path = formats::prep_manifest_path(config);
  formats::check_writable(config.geometry ? std::vector{outcome.mesh, outcome.report, manifest_path}
                                          : std::vector{outcome.mesh, georef, outcome.report, manifest_path},
                          overwrite);
  // What build/ is made from, taken before meshing: the inputs as prep read them.
  const auto manifest = formats::prep_manifest(config);

  nlohmann::ordered_json report;
  try {
    if (config.geometry) {
      const MeshStatistics stats = mesh_geo_file(config.geometry->geo, config.geometry->dimension, outcome.mesh, overwrite,
                                                   config.mesh.size);
      report = lab_report_json(config, stats);
    } else {
      report = prepare_terrain_mesh(config, outcome.mesh, georef, overwrite);
    }
  } catch (const std::string& gmsh_error) {  // gmsh 4.8 throws its last error message
    throw std::runtime_error("gmsh: " + gmsh_error);
  }
  formats::atomic_write_text(outcome.report, report.dump(2) + "\n", overwrite);
  // Last: a build/ with a manifest is complete (run and post compare it with the case).
  formats::write_prep_manifest(manifest, manifest_path, overwrite);
  // The time taken goes to the terminal only: the report must be the same for the same
  // inputs (DESIGN: deterministic outputs), so that a re-run can be compared byte for byte.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.summary = report_summary(report) + fmt::format("time           {:.2f} s\n", seconds);
  return outcome;
}

}  // namespace slidewave::preproc
