// build/georef.json: how the local metric frame of mesh.msh and of the solver's results maps
// back to the DEM's CRS, and the DEM grid (cropped to the AOI) that post rasterizes onto.
//   x_crs = x_local + origin[0], y_crs = y_local + origin[1], z unchanged (m above the DEM datum)
// Written by prep, read by post (and by anyone who wants CRS coordinates back).
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace slidewave::formats {

struct GridDefinition {
  // GDAL geotransform: x = gt[0] + col gt[1] + row gt[2], y = gt[3] + col gt[4] + row gt[5]
  // (corner of the cell, GDAL's convention).
  std::array<double, 6> geotransform{};
  int columns = 0;
  int rows = 0;
};

struct Georef {
  std::string crs_wkt;              // WKT2 of the DEM's (projected, metric) CRS
  int epsg = 0;                     // its EPSG code, 0 when it has none
  std::string crs_name;             // e.g. "WGS 84 / UTM zone 33N"
  std::array<double, 2> origin{};   // CRS coordinates of the local (0, 0)
  GridDefinition dem_grid;          // the DEM cells covering the AOI (JSON: dem.geotransform, dem.size)
  std::array<double, 4> aoi{};      // xmin, ymin, xmax, ymax in CRS units
  std::string dem;                  // file name of the source DEM (informative)

  std::array<double, 2> to_local(double x_crs, double y_crs) const { return {x_crs - origin[0], y_crs - origin[1]}; }
  std::array<double, 2> to_crs(double x_local, double y_local) const { return {x_local + origin[0], y_local + origin[1]}; }
};

nlohmann::ordered_json to_json(const Georef& georef);
// Throws InputError naming `source` and the key when a field is missing or malformed.
Georef georef_from_json(const nlohmann::json& json, const std::filesystem::path& source);

// Written to a temporary name and renamed when complete.
void write_georef(const Georef& georef, const std::filesystem::path& path);
Georef read_georef(const std::filesystem::path& path);

// The round point near the AOI centre that prep uses as local origin: the centre rounded to
// a multiple of 100 m, so local coordinates stay small (float-friendly) and easy to read.
std::array<double, 2> round_origin(const std::array<double, 4>& aoi);

}  // namespace slidewave::formats
