#include "formats/georef.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"

namespace slidewave::formats {

nlohmann::ordered_json to_json(const Georef& g) {
  nlohmann::ordered_json j;
  j["crs"] = {{"name", g.crs_name}, {"epsg", g.epsg}, {"wkt", g.crs_wkt}};
  j["origin"] = g.origin;
  j["local_frame"] = "x_crs = x_local + origin[0], y_crs = y_local + origin[1], z = elevation (m)";
  // DESIGN: "DEM grid (geotransform, size)"; size = [columns, rows] as GDAL's RasterXSize, RasterYSize.
  j["dem"] = {{"file", g.dem},
              {"geotransform", g.dem_grid.geotransform},
              {"size", {g.dem_grid.columns, g.dem_grid.rows}}};
  j["aoi"] = g.aoi;
  return j;
}

namespace {

template <typename T>
T field(const nlohmann::json& j, const char* key, const std::string& path, const std::filesystem::path& source) {
  if (!j.contains(key)) throw InputError(Diagnostic{source, 0, path + key, "missing"});
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(Diagnostic{source, 0, path + key, "has the wrong type"});
  }
}

}  // namespace

Georef georef_from_json(const nlohmann::json& j, const std::filesystem::path& source) {
  Georef g;
  const auto crs = field<nlohmann::json>(j, "crs", "", source);
  g.crs_name = field<std::string>(crs, "name", "crs.", source);
  g.epsg = field<int>(crs, "epsg", "crs.", source);
  g.crs_wkt = field<std::string>(crs, "wkt", "crs.", source);
  g.origin = field<std::array<double, 2>>(j, "origin", "", source);
  const auto grid = field<nlohmann::json>(j, "dem", "", source);
  g.dem_grid.geotransform = field<std::array<double, 6>>(grid, "geotransform", "dem.", source);
  const auto size = field<std::array<int, 2>>(grid, "size", "dem.", source);
  g.dem_grid.columns = size[0];
  g.dem_grid.rows = size[1];
  if (grid.contains("file")) g.dem = field<std::string>(grid, "file", "dem.", source);
  g.aoi = field<std::array<double, 4>>(j, "aoi", "", source);
  return g;
}

void write_georef(const Georef& georef, const std::filesystem::path& path) {
  atomic_write_text(path, to_json(georef).dump(2) + "\n", Overwrite::allow);
}

Georef read_georef(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Diagnostic{path, 0, "", "cannot open (run `slidewave prep` first)"});
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(Diagnostic{path, 0, "", std::string("not valid JSON: ") + e.what()});
  }
  return georef_from_json(j, path);
}

std::array<double, 2> round_origin(const std::array<double, 4>& aoi) {
  return {std::round(0.5 * (aoi[0] + aoi[2]) / 100.0) * 100.0, std::round(0.5 * (aoi[1] + aoi[3]) / 100.0) * 100.0};
}

}  // namespace slidewave::formats
