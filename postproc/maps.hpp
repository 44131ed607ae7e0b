// The maps of out/maps/ from run/envelopes.h5: one Float32 GeoTIFF per quantity (DEFLATE,
// tiled, nodata -9999, the DEM's CRS, band unit and description: QGIS shows them as they
// are), georeferenced back from the local frame: x_crs = x_local + origin.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/georef.hpp"
#include "solver/monitors/envelopes.hpp"

namespace slidewave::postproc {

inline constexpr double kNoData = -9999.0;

struct MapLayer {
  std::string name;         // file stem: eta_max, h_max, ...
  std::string units;        // UDUNITS
  std::string description;  // band description
  std::vector<double> values;  // row-major north-up; NaN = nodata
};

// The seven maps of DESIGN.md: eta_max, h_max, speed_max, arrival_time, slide_h_max,
// deposit_thickness (the final slide thickness where there is slide), bed_change (final
// minus initial slide thickness: negative where the slide left, positive where it came to
// rest; nodata where the bed never carried slide).
std::vector<MapLayer> map_layers(const solver::monitors::EnvelopeMaps& maps);

// GDAL geotransform of the output grid in the CRS.
std::array<double, 6> crs_geotransform(const solver::monitors::OutputGrid& grid, const formats::Georef& georef);

// Writes one layer as a GeoTIFF at `path` (the caller makes it atomic).
void write_geotiff(const std::filesystem::path& path, const solver::monitors::OutputGrid& grid, const formats::Georef& georef,
                   const MapLayer& layer);

}  // namespace slidewave::postproc
