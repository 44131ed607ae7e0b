#include "preproc/raster_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>

namespace slidewave::preproc {

namespace {

// The cells of the AOI, the dam's, the slide's (thickness > 0 off the dam) with its volume,
// and the DEM's elevation range in the AOI.
void classify_cells(const TerrainInputs& in, RasterAnalysis& a) {
  const auto& dem = in.dem;
  const auto& aoi = in.georef.aoi;
  const int nx = dem.grid.columns, ny = dem.grid.rows;
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  a.in_aoi.assign(n, 0);
  a.dam.assign(n, 0);
  a.lake.assign(n, 0);
  a.slide.assign(n, 0);
  a.dem_min = std::numeric_limits<double>::infinity();
  a.dem_max = -a.dem_min;
  const double cell_area = dem.cell_area();
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * nx + c;
      const auto p = dem.centre(c, r);
      if (p[0] < aoi[0] || p[0] > aoi[2] || p[1] < aoi[1] || p[1] > aoi[3]) continue;
      a.in_aoi[i] = 1;
      const double z = dem.values[i];
      if (std::isnan(z) || std::isnan(in.failure.values[i])) continue;  // reported by the input checks
      a.dem_min = std::min(a.dem_min, z);
      a.dem_max = std::max(a.dem_max, z);
      a.dam[i] = !in.dam.empty() && inside_rings(in.dam, p[0], p[1]);
      const double thickness = z - in.failure.values[i];
      if (thickness > 0.0 && !a.dam[i]) {
        a.slide[i] = 1;
        a.slide_volume += thickness * cell_area;
        a.slide_area += cell_area;
        a.max_slide_thickness = std::max(a.max_slide_thickness, thickness);
      }
    }
}

// The DEM cell of the reservoir's seed, or none (and a problem) when the level or the seed
// cannot give a lake.
std::optional<std::size_t> lake_seed(const formats::CaseConfig& config, const TerrainInputs& in, const RasterAnalysis& a,
                                     std::vector<formats::Diagnostic>& problems) {
  const auto& dem = in.dem;
  const auto& aoi = in.georef.aoi;
  const auto& reservoir = *config.reservoir;
  if (!(reservoir.level > a.dem_min && reservoir.level < a.dem_max)) {
    problems.push_back({config.case_file, 0, "reservoir.level",
                        fmt::format("{:.2f} m lies outside the DEM's elevation range in the AOI [{:.2f}, {:.2f}] m",
                                    reservoir.level, a.dem_min, a.dem_max)});
    return std::nullopt;
  }
  const double sx = reservoir.seed[0], sy = reservoir.seed[1];
  if (sx <= aoi[0] || sx >= aoi[2] || sy <= aoi[1] || sy >= aoi[3]) {
    problems.push_back({config.case_file, 0, "reservoir.seed",
                        fmt::format("({:.1f}, {:.1f}) lies outside the AOI/DEM: give a point in the lake", sx, sy)});
    return std::nullopt;
  }
  const int nx = dem.grid.columns, ny = dem.grid.rows;
  const int sc = std::clamp(static_cast<int>((sx - dem.grid.geotransform[0]) / dem.cell_width()), 0, nx - 1);
  const int sr = std::clamp(static_cast<int>((dem.grid.geotransform[3] - sy) / dem.cell_height()), 0, ny - 1);
  const std::size_t seed = static_cast<std::size_t>(sr) * nx + sc;
  if (!(dem.values[seed] < reservoir.level)) {
    problems.push_back({config.case_file, 0, "reservoir.seed",
                        fmt::format("the ground at the seed ({:.1f}, {:.1f}) is at {:.2f} m, above the level {:.2f} m: "
                                    "give a point in the lake",
                                    sx, sy, dem.values[seed], reservoir.level)});
    return std::nullopt;
  }
  if (a.dam[seed]) {
    problems.push_back({config.case_file, 0, "reservoir.seed", "lies inside the dam footprint"});
    return std::nullopt;
  }
  return seed;
}

// Breadth-first flood fill from the seed below the level, 4-connected, the dam cells a
// barrier: the lake's cells, area, volume and depth.
void flood_lake(const ElevationGrid& dem, double level, std::size_t seed, RasterAnalysis& a) {
  const int nx = dem.grid.columns, ny = dem.grid.rows;
  const double cell_area = dem.cell_area();
  std::deque<std::size_t> queue{seed};
  a.lake[seed] = 1;
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int r = static_cast<int>(i / nx), c = static_cast<int>(i % nx);
    a.water_volume += (level - dem.values[i]) * cell_area;
    a.lake_area += cell_area;
    a.max_water_depth = std::max(a.max_water_depth, level - dem.values[i]);
    const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      const int rr = r + dr[k], cc = c + dc[k];
      if (rr < 0 || rr >= ny || cc < 0 || cc >= nx) continue;
      const std::size_t j = static_cast<std::size_t>(rr) * nx + cc;
      if (!a.in_aoi[j]) {
        a.lake_reaches_aoi_edge = true;
        continue;
      }
      if (a.lake[j] || a.dam[j] || !(dem.values[j] < level)) continue;
      a.lake[j] = 1;
      queue.push_back(j);
    }
  }
}

}  // namespace

RasterAnalysis analyse_rasters(const formats::CaseConfig& config, const TerrainInputs& in,
                               std::vector<formats::Diagnostic>& problems) {
  RasterAnalysis a;
  classify_cells(in, a);
  const auto& terrain = *config.terrain;
  const auto slide_path = terrain.failure_surface ? *terrain.failure_surface : *terrain.slide_thickness;
  if (a.slide_area == 0.0)
    problems.push_back({slide_path, 0, terrain.failure_surface ? "terrain.failure_surface" : "terrain.slide_thickness",
                        terrain.failure_surface
                            ? "the failure surface lies above (or on) the DEM everywhere in the AOI: the landslide is empty"
                            : "the slide thickness is zero everywhere in the AOI: the landslide is empty"});
  if (!config.reservoir) return a;
  if (const auto seed = lake_seed(config, in, a, problems)) flood_lake(in.dem, config.reservoir->level, *seed, a);
  return a;
}

}  // namespace slidewave::preproc
