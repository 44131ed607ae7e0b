// What post needs of build/georef.json: the CRS of the DEM, the origin of the local metric
// frame (x_local = x_crs - origin) and the DEM grid. Interim reader until formats/georef.*
// (the prep stage's writer and reader) lands; it accepts the layouts
//   {"crs": {"wkt": ..., "epsg": N} | "crs_wkt": ..., "epsg": N,
//    "origin": [x, y] | {"x": .., "y": ..},
//    "dem": {"geotransform": [6], "size": [nx, ny]} | "geotransform": [6], "size": [nx, ny],
//    "aoi": [xmin, ymin, xmax, ymax]}
#pragma once

#include <array>
#include <filesystem>
#include <string>

namespace slidewave::postproc {

struct Georef {
  std::string crs_wkt;                 // WKT of the DEM's CRS
  int epsg = 0;                        // 0 when unknown
  std::array<double, 2> origin{};      // CRS coordinates of the local origin
  std::array<double, 6> dem_geotransform{};
  int dem_nx = 0, dem_ny = 0;
  std::array<double, 4> aoi{};         // xmin, ymin, xmax, ymax (CRS)
  double origin_z = 0.0;               // elevations are absolute unless prep shifts them
};

// Throws formats::InputError naming the file when it is missing or malformed.
Georef read_georef(const std::filesystem::path& path);

// For tests and lab cases: writes a georef.json in the layout above.
void write_georef(const std::filesystem::path& path, const Georef& georef);

}  // namespace slidewave::postproc
