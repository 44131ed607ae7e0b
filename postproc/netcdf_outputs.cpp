#include "postproc/netcdf_outputs.hpp"

#include <fmt/format.h>
#include <netcdf.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include "postproc/maps.hpp"

namespace slidewave::postproc {

namespace mon = solver::monitors;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An open netCDF file; every call is checked, naming the file and what failed.
class NcFile {
 public:
  explicit NcFile(const std::filesystem::path& path) : path_(path) {
    check(nc_create(path.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &id_), "create");
    check(nc_set_fill(id_, NC_NOFILL, nullptr), "set fill mode");
  }
  ~NcFile() { if (open_) nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw std::runtime_error(path_.string() + ": netCDF cannot " + what + ": " + nc_strerror(status));
  }
  int dim(const std::string& name, std::size_t length) {
    int d;
    check(nc_def_dim(id_, name.c_str(), length, &d), "define dimension " + name);
    return d;
  }
  int var(const std::string& name, nc_type type, std::vector<int> dims) {
    int v;
    check(nc_def_var(id_, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &v), "define " + name);
    return v;
  }
  void text(int var, const std::string& name, const std::string& value) {
    check(nc_put_att_text(id_, var, name.c_str(), value.size(), value.c_str()), "write attribute " + name);
  }
  void number(int var, const std::string& name, double value) {
    check(nc_put_att_double(id_, var, name.c_str(), NC_DOUBLE, 1, &value), "write attribute " + name);
  }
  void fill(int var, nc_type type, double value) {
    if (type == NC_FLOAT) {
      const float f = static_cast<float>(value);
      check(nc_put_att_float(id_, var, "_FillValue", NC_FLOAT, 1, &f), "write _FillValue");
    } else {
      check(nc_put_att_double(id_, var, "_FillValue", NC_DOUBLE, 1, &value), "write _FillValue");
    }
  }
  void end_definitions() { check(nc_enddef(id_), "leave define mode"); }
  void put(int var, const std::vector<double>& values) {
    if (!values.empty()) check(nc_put_var_double(id_, var, values.data()), "write variable");
  }
  void put(int var, const std::vector<float>& values) {
    if (!values.empty()) check(nc_put_var_float(id_, var, values.data()), "write variable");
  }
  void put(int var, const std::vector<int>& values) {
    if (!values.empty()) check(nc_put_var_int(id_, var, values.data()), "write variable");
  }
  void put(int var, const std::vector<char>& values) {
    if (!values.empty()) check(nc_put_var_text(id_, var, values.data()), "write variable");
  }
  void close() {
    check(nc_close(id_), "close");
    open_ = false;
  }
  // A scalar variable that only carries attributes (grid mapping, geometry container).
  void put_scalar(int var, const std::string& name) {
    const int zero = 0;
    check(nc_put_var_int(id_, var, &zero), "write " + name);
  }
  int id() const { return id_; }

 private:
  std::filesystem::path path_;
  int id_ = -1;
  bool open_ = true;
};

void global_attributes(NcFile& nc, const std::string& title, const char* feature_type) {
  nc.text(NC_GLOBAL, "Conventions", "CF-1.8");
  nc.text(NC_GLOBAL, "title", title);
  nc.text(NC_GLOBAL, "source", "slidewave (PFEM simulation of landslide-generated impulse waves)");
  nc.text(NC_GLOBAL, "references", "Franci et al., 3D simulation of Vajont disaster. Part 1 (PFEM formulation)");
  if (feature_type) nc.text(NC_GLOBAL, "featureType", feature_type);
}

// The CRS as a CF grid-mapping variable: crs_wkt (CF 1.7+) and spatial_ref (GDAL) always,
// the CF grid_mapping_name and parameters for the projections QGIS/CF readers expect most
// (transverse Mercator: UTM), from GDAL's parsed parameters.
int grid_mapping(NcFile& nc, const std::string& wkt) {
  const int v = nc.var("crs", NC_INT, {});
  if (wkt.empty()) {
    nc.text(v, "long_name", "local metric frame of the case (no CRS)");
    return v;
  }
  nc.text(v, "crs_wkt", wkt);
  nc.text(v, "spatial_ref", wkt);
  OGRSpatialReference srs;
  if (srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) return v;
  const char* projection = srs.GetAttrValue("PROJECTION");
  if (projection && std::string(projection) == SRS_PT_TRANSVERSE_MERCATOR) {
    nc.text(v, "grid_mapping_name", "transverse_mercator");
    nc.number(v, "scale_factor_at_central_meridian", srs.GetProjParm(SRS_PP_SCALE_FACTOR, 1.0));
    nc.number(v, "longitude_of_central_meridian", srs.GetProjParm(SRS_PP_CENTRAL_MERIDIAN, 0.0));
    nc.number(v, "latitude_of_projection_origin", srs.GetProjParm(SRS_PP_LATITUDE_OF_ORIGIN, 0.0));
    nc.number(v, "false_easting", srs.GetProjParm(SRS_PP_FALSE_EASTING, 0.0));
    nc.number(v, "false_northing", srs.GetProjParm(SRS_PP_FALSE_NORTHING, 0.0));
    nc.number(v, "semi_major_axis", srs.GetSemiMajor());
    nc.number(v, "inverse_flattening", srs.GetInvFlattening());
  }
  if (const char* code = srs.GetAuthorityCode(nullptr); code && srs.GetAuthorityName(nullptr))
    nc.text(v, "epsg_code", std::string(srs.GetAuthorityName(nullptr)) + ":" + code);
  return v;
}

int time_variable(NcFile& nc, int time_dim) {
  const int v = nc.var("time", NC_DOUBLE, {time_dim});
  nc.text(v, "standard_name", "time");
  nc.text(v, "long_name", "time since the release of the slide");
  nc.text(v, "units", "s");
  nc.text(v, "axis", "T");
  return v;
}

void xy_attributes(NcFile& nc, int x, int y, bool projected, const char* what) {
  if (projected) {  // lab cases: local coordinates, for which CF has no standard name
    nc.text(x, "standard_name", "projection_x_coordinate");
    nc.text(y, "standard_name", "projection_y_coordinate");
  }
  nc.text(x, "long_name", std::string("x of the ") + what);
  nc.text(y, "long_name", std::string("y of the ") + what);
  nc.text(x, "units", "m");
  nc.text(y, "units", "m");
}

// Names as a char(instance, strlen) variable padded with NULs.
std::vector<char> name_table(const std::vector<std::string>& names, std::size_t width) {
  std::vector<char> table(names.size() * width, '\0');
  for (std::size_t k = 0; k < names.size(); ++k) std::copy(names[k].begin(), names[k].end(), table.begin() + k * width);
  return table;
}

std::size_t name_width(const std::vector<std::string>& names) {
  std::size_t width = 1;
  for (const auto& n : names) width = std::max(width, n.size());
  return width;
}

// The series of one quantity for every instance, as (instance, time), NaN where absent.
std::vector<double> instance_by_time(const std::vector<const Station*>& stations, const std::string& quantity,
                                     std::size_t nt) {
  std::vector<double> values(stations.size() * nt, kNaN);
  for (std::size_t k = 0; k < stations.size(); ++k)
    if (const Quantity* q = stations[k]->find(quantity))
      std::copy(q->values.begin(), q->values.begin() + static_cast<std::ptrdiff_t>(std::min(nt, q->values.size())),
                values.begin() + static_cast<std::ptrdiff_t>(k * nt));
  return values;
}

std::string units_of(const std::vector<const Station*>& stations, const std::string& quantity, const char* fallback) {
  for (const Station* s : stations)
    if (const Quantity* q = s->find(quantity); q && !q->units.empty()) return q->units;
  return fallback;
}

std::string fmt_geotransform(const std::array<double, 6>& gt) {
  return fmt::format("{} {} {} {} {} {}", gt[0], gt[1], gt[2], gt[3], gt[4], gt[5]);
}

struct SeriesVariable {
  const char* quantity;     // column quantity in monitors.h5
  const char* name;         // netCDF variable
  const char* long_name;
  const char* standard_name;  // "" when CF has none
  const char* fallback_units;
};

// The (instance, time) variables of the quantities that some station has, with their CF
// attributes (`geometry`: the geometry container, "" for none; `extra`: the kind's own
// attributes, last), and their values to write once the definitions end.
template <class Extra>
std::vector<std::pair<int, std::vector<double>>> define_series(NcFile& nc, std::span<const SeriesVariable> variables,
                                                               const std::vector<const Station*>& stations,
                                                               std::vector<int> dims, std::size_t nt,
                                                               const char* coordinates, const char* geometry,
                                                               Extra&& extra) {
  std::vector<std::pair<int, std::vector<double>>> data;
  for (const auto& sv : variables) {
    bool present = false;
    for (const Station* s : stations) present = present || s->find(sv.quantity);
    if (!present) continue;
    const int v = nc.var(sv.name, NC_DOUBLE, dims);
    nc.text(v, "long_name", sv.long_name);
    if (*sv.standard_name) nc.text(v, "standard_name", sv.standard_name);
    nc.text(v, "units", units_of(stations, sv.quantity, sv.fallback_units));
    nc.fill(v, NC_DOUBLE, kNaN);
    nc.text(v, "coordinates", coordinates);
    if (*geometry) nc.text(v, "geometry", geometry);
    nc.text(v, "grid_mapping", "crs");
    extra(v, sv);
    data.emplace_back(v, instance_by_time(stations, sv.quantity, nt));
  }
  return data;
}

// The point halfway along a polyline (its first point when it has no length).
std::array<double, 2> line_middle(const std::vector<std::array<double, 2>>& line) {
  double total = 0.0;
  for (std::size_t p = 0; p + 1 < line.size(); ++p)
    total += std::hypot(line[p + 1][0] - line[p][0], line[p + 1][1] - line[p][1]);
  double walked = 0.0;
  for (std::size_t p = 0; p + 1 < line.size(); ++p) {
    const double length = std::hypot(line[p + 1][0] - line[p][0], line[p + 1][1] - line[p][1]);
    if (walked + length >= 0.5 * total && length > 0.0) {
      const double t = (0.5 * total - walked) / length;
      return {line[p][0] + t * (line[p + 1][0] - line[p][0]), line[p][1] + t * (line[p + 1][1] - line[p][1])};
    }
    walked += length;
  }
  return line.front();
}

}  // namespace

void write_sections_nc(const std::filesystem::path& path, const Series& series,
                       const std::vector<SectionGeometry>& sections, const std::string& crs_wkt) {
  const auto stations = series.of_kind("section");
  std::vector<const SectionGeometry*> geometry;
  std::vector<std::string> names;
  for (const Station* s : stations) {
    const auto it = std::find_if(sections.begin(), sections.end(), [&](const SectionGeometry& g) { return g.name == s->name; });
    if (it == sections.end()) throw std::runtime_error("sections.nc: no line for section '" + s->name + "' in the case");
    geometry.push_back(&*it);
    names.push_back(s->name);
  }
  const std::size_t nt = series.time.size(), ns = stations.size();
  std::size_t nodes = 0;
  for (const auto* g : geometry) nodes += g->line.size();
  const bool projected = !crs_wkt.empty();

  NcFile nc(path);
  global_attributes(nc, "Discharge through vertical sections", "timeSeries");
  const int d_time = nc.dim("time", nt), d_section = nc.dim("section", ns);
  const int d_strlen = nc.dim("name_strlen", name_width(names)), d_node = nc.dim("node", std::max<std::size_t>(nodes, 1));
  const int v_time = time_variable(nc, d_time);
  const int v_crs = grid_mapping(nc, crs_wkt);
  const int v_name = nc.var("section_name", NC_CHAR, {d_section, d_strlen});
  nc.text(v_name, "cf_role", "timeseries_id");
  nc.text(v_name, "long_name", "name of the section in the case file");
  // The representative point of each section: the middle of its polyline.
  const int v_x = nc.var("x", NC_DOUBLE, {d_section}), v_y = nc.var("y", NC_DOUBLE, {d_section});
  xy_attributes(nc, v_x, v_y, projected, "middle of the section line");
  const int v_geometry = nc.var("section_line", NC_INT, {});
  nc.text(v_geometry, "geometry_type", "line");
  nc.text(v_geometry, "node_count", "node_count");
  nc.text(v_geometry, "node_coordinates", "x_node y_node");
  nc.text(v_geometry, "grid_mapping", "crs");
  const int v_count = nc.var("node_count", NC_INT, {d_section});
  nc.text(v_count, "long_name", "number of vertices of each section line");
  const int v_xn = nc.var("x_node", NC_DOUBLE, {d_node}), v_yn = nc.var("y_node", NC_DOUBLE, {d_node});
  xy_attributes(nc, v_xn, v_yn, projected, "section line vertices");
  nc.text(v_xn, "axis", "X");
  nc.text(v_yn, "axis", "Y");

  static const SeriesVariable kVariables[] = {
      {"water_discharge", "water_discharge", "water discharge through the section", "", "m3 s-1"},
      {"water_area", "water_area", "wetted area of the section", "", "m2"},
      {"water_max_level", "water_max_level", "highest water elevation on the section", "", "m"},
      {"water_mean_level", "water_mean_level", "water-surface elevation averaged over the wetted width", "", "m"},
      {"wetted_width", "wetted_width", "wetted width of the section", "", "m"},
      {"slide_discharge", "slide_discharge", "slide discharge through the section", "", "m3 s-1"},
      {"slide_area", "slide_area", "area of the section occupied by slide", "", "m2"},
  };
  const auto data = define_series(nc, kVariables, stations, {d_section, d_time}, nt, "x y section_name", "section_line",
                                  [&](int v, const SeriesVariable& sv) {
                                    if (std::string(sv.quantity).find("discharge") == std::string::npos) return;
                                    nc.text(v, "sign_convention", kDischargeSign);
                                    nc.text(v, "comment",
                                            "integral of v.n over the part of the vertical cut occupied by the material");
                                  });
  nc.end_definitions();

  nc.put(v_time, series.time);
  nc.put(v_name, name_table(names, name_width(names)));
  std::vector<double> xs, ys, xn, yn;
  std::vector<int> counts;
  for (const auto* g : geometry) {
    const auto middle = line_middle(g->line);
    xs.push_back(middle[0]);
    ys.push_back(middle[1]);
    counts.push_back(static_cast<int>(g->line.size()));
    for (const auto& p : g->line) { xn.push_back(p[0]); yn.push_back(p[1]); }
  }
  if (xn.empty()) { xn.push_back(kNaN); yn.push_back(kNaN); }
  nc.put(v_x, xs);
  nc.put(v_y, ys);
  nc.put(v_count, counts);
  nc.put(v_xn, xn);
  nc.put(v_yn, yn);
  nc.put_scalar(v_geometry, "section_line");
  nc.put_scalar(v_crs, "crs");
  for (const auto& [v, values] : data) nc.put(v, values);
  nc.close();
}

void write_probes_nc(const std::filesystem::path& path, const Series& series, const std::vector<ProbeLocation>& probes,
                     const std::string& crs_wkt) {
  std::vector<const Station*> stations = series.of_kind("probe");
  for (const Station* g : series.of_kind("gauge")) stations.push_back(g);
  std::vector<std::string> names;
  std::vector<double> xs, ys, zs;
  std::vector<int> gauge_flags;
  for (const Station* s : stations) {
    const auto it = std::find_if(probes.begin(), probes.end(), [&](const ProbeLocation& p) { return p.name == s->name; });
    if (it == probes.end()) throw std::runtime_error("probes.nc: no position for probe '" + s->name + "' in the case");
    names.push_back(s->name);
    xs.push_back(it->x);
    ys.push_back(it->y);
    zs.push_back(it->z.value_or(kNaN));
    gauge_flags.push_back(s->kind == "gauge" ? 1 : 0);
  }
  const std::size_t nt = series.time.size(), np = stations.size();
  NcFile nc(path);
  global_attributes(nc, "Probe and surface-gauge time series", "timeSeries");
  const int d_time = nc.dim("time", nt), d_station = nc.dim("station", np), d_strlen = nc.dim("name_strlen", name_width(names));
  const int v_time = time_variable(nc, d_time);
  const int v_crs = grid_mapping(nc, crs_wkt);
  const int v_name = nc.var("station_name", NC_CHAR, {d_station, d_strlen});
  nc.text(v_name, "cf_role", "timeseries_id");
  nc.text(v_name, "long_name", "name of the probe or gauge in the case file");
  const int v_x = nc.var("x", NC_DOUBLE, {d_station}), v_y = nc.var("y", NC_DOUBLE, {d_station});
  xy_attributes(nc, v_x, v_y, !crs_wkt.empty(), "probe");
  const int v_z = nc.var("z", NC_DOUBLE, {d_station});
  nc.text(v_z, "standard_name", "altitude");
  nc.text(v_z, "long_name", "elevation of a point probe (fill for surface gauges)");
  nc.text(v_z, "units", "m");
  nc.text(v_z, "positive", "up");
  nc.text(v_z, "axis", "Z");
  nc.fill(v_z, NC_DOUBLE, kNaN);
  const int v_kind = nc.var("surface_gauge", NC_INT, {d_station});
  nc.text(v_kind, "long_name", "kind of station");
  const int flags[] = {0, 1};
  nc.check(nc_put_att_int(nc.id(), v_kind, "flag_values", NC_INT, 2, flags), "write flag_values");
  nc.text(v_kind, "flag_meanings", "point_probe surface_gauge");

  static const SeriesVariable kVariables[] = {
      {"pressure", "pressure", "pressure interpolated at the probe", "", "Pa"},
      {"vx", "velocity_x", "x velocity at the probe", "", "m s-1"},
      {"vy", "velocity_y", "y velocity at the probe (2D: vertical)", "", "m s-1"},
      {"vz", "velocity_z", "z (upward) velocity at the probe", "upward_sea_water_velocity", "m s-1"},
      {"eta", "water_surface_elevation", "water-surface elevation at the gauge", "", "m"},
      {"depth", "water_depth", "water depth at the gauge", "", "m"},
  };
  const auto data = define_series(nc, kVariables, stations, {d_station, d_time}, nt, "x y z station_name", "",
                                  [](int, const SeriesVariable&) {});
  nc.end_definitions();
  nc.put(v_time, series.time);
  nc.put(v_name, name_table(names, name_width(names)));
  nc.put(v_x, xs);
  nc.put(v_y, ys);
  nc.put(v_z, zs);
  nc.put(v_kind, gauge_flags);
  nc.put_scalar(v_crs, "crs");
  for (const auto& [v, values] : data) nc.put(v, values);
  nc.close();
}

void write_maxima_nc(const std::filesystem::path& path, const mon::EnvelopeMaps& maps, const formats::Georef& georef) {
  const mon::OutputGrid& grid = maps.grid;
  const auto gt = crs_geotransform(grid, georef);
  NcFile nc(path);
  global_attributes(nc, "Maximum-value maps (envelopes) of the run", nullptr);
  nc.number(NC_GLOBAL, "wet_threshold", maps.wet_threshold);
  const int d_y = nc.dim("y", static_cast<std::size_t>(grid.ny)), d_x = nc.dim("x", static_cast<std::size_t>(grid.nx));
  const int v_x = nc.var("x", NC_DOUBLE, {d_x}), v_y = nc.var("y", NC_DOUBLE, {d_y});
  xy_attributes(nc, v_x, v_y, !georef.crs_wkt.empty(), "cell centre");
  nc.text(v_x, "axis", "X");
  nc.text(v_y, "axis", "Y");
  const int v_crs = grid_mapping(nc, georef.crs_wkt);
  // GDAL reads this to restore the exact grid (cell edges, north-up).
  nc.text(v_crs, "GeoTransform", fmt_geotransform(gt));
  auto layers = map_layers(maps);
  layers.push_back({"bed_elevation", "m", "elevation of the rigid bed (terrain, failure surface under the slide)", grid.bed});
  layers.push_back({"time_of_h_max", "s", "time of the maximum water depth, since release", maps.time_of_h_max});
  std::vector<std::pair<int, std::vector<float>>> data;
  for (const auto& layer : layers) {
    const int v = nc.var(layer.name, NC_FLOAT, {d_y, d_x});
    nc.text(v, "long_name", layer.description);
    nc.text(v, "units", layer.units);
    if (layer.name == "bed_elevation") nc.text(v, "standard_name", "bedrock_altitude");
    nc.fill(v, NC_FLOAT, kNoData);
    nc.text(v, "grid_mapping", "crs");
    std::vector<float> values(layer.values.size());
    for (std::size_t c = 0; c < values.size(); ++c)
      values[c] = std::isnan(layer.values[c]) ? static_cast<float>(kNoData) : static_cast<float>(layer.values[c]);
    data.emplace_back(v, std::move(values));
  }
  nc.end_definitions();
  std::vector<double> xs(static_cast<std::size_t>(grid.nx)), ys(static_cast<std::size_t>(grid.ny));
  for (int i = 0; i < grid.nx; ++i) xs[static_cast<std::size_t>(i)] = gt[0] + (i + 0.5) * gt[1];
  for (int j = 0; j < grid.ny; ++j) ys[static_cast<std::size_t>(j)] = gt[3] + (j + 0.5) * gt[5];
  nc.put(v_x, xs);
  nc.put(v_y, ys);
  nc.put_scalar(v_crs, "crs");
  for (const auto& [v, values] : data) nc.put(v, values);
  nc.close();
}

}  // namespace slidewave::postproc
