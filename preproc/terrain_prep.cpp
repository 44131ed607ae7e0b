#include "preproc/terrain_prep.hpp"

#include <cmath>

#include "formats/georef.hpp"

#include "preproc/raster_analysis.hpp"
#include "preproc/terrain_inputs.hpp"
#include "preproc/terrain_mesh.hpp"

namespace slidewave::preproc {
namespace {

struct CheckedInputs {
  TerrainInputs inputs;
  RasterAnalysis rasters;
};

CheckedInputs load_and_check(const formats::CaseConfig& config, std::vector<formats::Diagnostic>& problems) {
  CheckedInputs c;
  if (config.mesh.size <= 0.0)
    problems.push_back({config.case_file, 0, "mesh.size", "must be > 0 (the element size in m)"});
  c.inputs = load_terrain_inputs(config, problems);
  // The raster checks run whenever the rasters could be read, so that a bad dam and a bad
  // level are reported together.
  if (c.inputs.rasters_ready) c.rasters = analyse_rasters(config, c.inputs, problems);
  return c;
}

double round_to(double v, double unit) { return std::round(v / unit) * unit; }

nlohmann::ordered_json volume_entry(double mesh, double raster) {
  return {{"mesh", round_to(mesh, 1.0)},
          {"raster", round_to(raster, 1.0)},
          {"relative_difference_percent", raster > 0 ? round_to(100.0 * (mesh - raster) / raster, 1e-4) : 0.0}};
}

}  // namespace

std::vector<formats::Diagnostic> check_terrain_inputs(const formats::CaseConfig& config) {
  std::vector<formats::Diagnostic> problems;
  load_and_check(config, problems);
  return problems;
}

nlohmann::ordered_json prepare_terrain_mesh(const formats::CaseConfig& config, const std::filesystem::path& msh,
                                            const std::filesystem::path& georef_path, formats::Overwrite overwrite) {
  std::vector<formats::Diagnostic> problems;
  const CheckedInputs c = load_and_check(config, problems);
  if (!problems.empty()) throw formats::InputError(std::move(problems));

  nlohmann::ordered_json meshing = build_terrain_mesh(config, c.inputs, c.rasters, msh, overwrite);
  formats::atomic_write_text(georef_path, formats::to_json(c.inputs.georef).dump(2) + "\n", overwrite);

  const auto& g = c.inputs.georef;
  nlohmann::ordered_json report;
  report["case"] = config.info.name;
  report["kind"] = "terrain";
  report["crs"] = {{"name", g.crs_name}, {"epsg", g.epsg}};
  report["aoi"] = g.aoi;
  report["origin"] = g.origin;
  report["dem"] = {{"file", g.dem},
                   {"cell_size", {c.inputs.dem.cell_width(), c.inputs.dem.cell_height()}},
                   {"elevation_range", {c.rasters.dem_min, c.rasters.dem_max}}};
  report["mesh_sizes"] = {{"size", config.mesh.size}, {"growth", config.mesh.growth}, {"part_size", config.mesh.part_size}};
  auto measure = [&](const char* group) {
    for (const auto& entry : meshing["mesh"]["physical_groups"])
      if (entry["name"] == group && entry["dimension"] == 3) return entry["measure"].get<double>();
    return 0.0;
  };
  nlohmann::ordered_json volumes;
  volumes["landslide"] = volume_entry(measure("landslide"), c.rasters.slide_volume);
  if (config.reservoir) volumes["water"] = volume_entry(measure("water"), c.rasters.water_volume);
  report["volumes"] = volumes;
  report["rasters"] = {{"slide_area_m2", round_to(c.rasters.slide_area, 1.0)},
                       {"max_slide_thickness_m", round_to(c.rasters.max_slide_thickness, 0.01)},
                       {"lake_area_m2", round_to(c.rasters.lake_area, 1.0)},
                       {"max_water_depth_m", round_to(c.rasters.max_water_depth, 0.01)},
                       {"lake_reaches_aoi_edge", c.rasters.lake_reaches_aoi_edge}};
  for (auto& [key, value] : meshing.items()) report[key] = value;
  return report;
}

}  // namespace slidewave::preproc
