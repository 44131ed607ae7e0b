// What the rasters say before any meshing: which cells slide, which hold the lake, and the
// volumes integrated on the DEM grid -- the reference the mesh volumes are compared with.
#pragma once

#include <cstddef>
#include <vector>

#include "formats/case_config.hpp"
#include "formats/errors.hpp"
#include "preproc/terrain_inputs.hpp"

namespace slidewave::preproc {

struct RasterAnalysis {
  // Per DEM cell (row-major), only cells whose centre lies in the AOI are ever set.
  std::vector<char> in_aoi, dam, lake, slide;
  double slide_volume = 0.0;   // sum over cells of max(DEM - failure surface, 0) * cell area (m3)
  double water_volume = 0.0;   // sum over lake cells of (level - DEM) * cell area (m3)
  double slide_area = 0.0, lake_area = 0.0;  // m2
  double max_slide_thickness = 0.0, max_water_depth = 0.0;
  double dem_min = 0.0, dem_max = 0.0;       // inside the AOI
  bool lake_reaches_aoi_edge = false;        // the lake is cut by the AOI: vertical walls there
};

// The lake is the set of cells below the level that are 4-connected to the seed's cell, the
// dam footprint's cells acting as a barrier (so only the reservoir upstream of the dam fills).
// Appends input problems (empty slide, seed above the level or outside the DEM, level outside
// the DEM's range) to `problems`.
RasterAnalysis analyse_rasters(const formats::CaseConfig& config, const TerrainInputs& inputs,
                               std::vector<formats::Diagnostic>& problems);

}  // namespace slidewave::preproc
