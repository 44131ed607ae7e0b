// Reading and checking the inputs of a real-terrain case: the DEM, the failure surface (or a
// slide-thickness raster), the dam footprint, the reservoir. Everything is checked before any
// meshing starts, and every problem found is reported at once (exit 3).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "formats/case_config.hpp"
#include "formats/errors.hpp"
#include "formats/georef.hpp"

namespace slidewave::preproc {

// A north-up elevation grid in CRS coordinates; values at cell centres, NaN where nodata.
struct ElevationGrid {
  formats::GridDefinition grid;
  std::vector<double> values;  // row-major, rows * columns

  double at(int column, int row) const { return values[static_cast<std::size_t>(row) * grid.columns + column]; }
  double cell_width() const { return grid.geotransform[1]; }
  double cell_height() const { return -grid.geotransform[5]; }
  double cell_area() const { return cell_width() * cell_height(); }
  std::array<double, 2> centre(int column, int row) const {
    return {grid.geotransform[0] + (column + 0.5) * cell_width(), grid.geotransform[3] - (row + 0.5) * cell_height()};
  }
  // Bilinear interpolation between cell centres (constant beyond the outermost centres).
  double sample(double x, double y) const;
};

using Ring = std::vector<std::array<double, 2>>;  // closed implicitly, CRS coordinates

struct TerrainInputs {
  ElevationGrid dem;       // cropped to the AOI (plus one cell where the raster has it)
  ElevationGrid failure;   // sliding surface elevations on the same grid
  formats::Georef georef;  // CRS, origin, grid, AOI
  std::vector<Ring> dam;   // outer rings of the footprint polygons (empty: no dam)
  bool rasters_ready = false;  // the rasters were read and are free of nodata in the AOI
};

// Loads and checks; appends every problem to `problems` (then the result must not be used).
TerrainInputs load_terrain_inputs(const formats::CaseConfig& config, std::vector<formats::Diagnostic>& problems);

// True when (x, y) lies inside one of the rings (even-odd rule).
bool inside_rings(const std::vector<Ring>& rings, double x, double y);

}  // namespace slidewave::preproc
