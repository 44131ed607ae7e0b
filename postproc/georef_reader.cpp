#include "postproc/georef_reader.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"

namespace slidewave::postproc {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& key, const std::string& message) {
  throw formats::InputError(formats::Diagnostic{path, 0, key, message});
}

const json* member(const json& j, std::initializer_list<const char*> path) {
  const json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at;
}

}  // namespace

Georef read_georef(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, "", "cannot open (run `slidewave prep` first)");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    fail(path, "", std::string("not valid JSON: ") + e.what());
  }
  Georef g;
  if (const json* w = member(j, {"crs", "wkt"}); w && w->is_string()) g.crs_wkt = *w;
  else if (const json* w2 = member(j, {"crs_wkt"}); w2 && w2->is_string()) g.crs_wkt = *w2;
  else fail(path, "crs.wkt", "missing: the CRS of the DEM as WKT");
  if (const json* e = member(j, {"crs", "epsg"}); e && e->is_number_integer()) g.epsg = *e;
  else if (const json* e2 = member(j, {"epsg"}); e2 && e2->is_number_integer()) g.epsg = *e2;
  const json* o = member(j, {"origin"});
  if (o && o->is_array() && o->size() >= 2) {
    g.origin = {(*o)[0].get<double>(), (*o)[1].get<double>()};
    if (o->size() >= 3) g.origin_z = (*o)[2].get<double>();
  } else if (o && o->is_object() && o->contains("x") && o->contains("y")) {
    g.origin = {(*o)["x"].get<double>(), (*o)["y"].get<double>()};
    if (o->contains("z")) g.origin_z = (*o)["z"].get<double>();
  } else {
    fail(path, "origin", "missing: the CRS coordinates [x, y] of the local origin");
  }
  const json* gt = member(j, {"dem", "geotransform"});
  if (!gt) gt = member(j, {"geotransform"});
  if (!gt || !gt->is_array() || gt->size() != 6) fail(path, "dem.geotransform", "missing: six numbers expected");
  for (int k = 0; k < 6; ++k) g.dem_geotransform[k] = (*gt)[k].get<double>();
  const json* size = member(j, {"dem", "size"});
  if (!size) size = member(j, {"size"});
  if (!size || !size->is_array() || size->size() != 2) fail(path, "dem.size", "missing: [nx, ny] expected");
  g.dem_nx = (*size)[0].get<int>();
  g.dem_ny = (*size)[1].get<int>();
  if (const json* aoi = member(j, {"aoi"}); aoi && aoi->is_array() && aoi->size() == 4)
    for (int k = 0; k < 4; ++k) g.aoi[k] = (*aoi)[k].get<double>();
  return g;
}

void write_georef(const std::filesystem::path& path, const Georef& g) {
  json j;
  j["crs"] = {{"wkt", g.crs_wkt}, {"epsg", g.epsg}};
  j["origin"] = {g.origin[0], g.origin[1]};
  j["dem"] = {{"geotransform", g.dem_geotransform}, {"size", {g.dem_nx, g.dem_ny}}};
  j["aoi"] = g.aoi;
  formats::atomic_write_text(path, j.dump(2) + "\n", formats::Overwrite::allow);
}

}  // namespace slidewave::postproc
