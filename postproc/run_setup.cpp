#include "postproc/run_setup.hpp"

#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <memory>

#include "postproc/gdal_handles.hpp"
#include "postproc/raster_sampler.hpp"

namespace slidewave::postproc {

namespace mon = solver::monitors;
using formats::Diagnostic;

namespace {

using Box = std::array<double, 4>;  // xmin, ymin, xmax, ymax in CRS units

// [xmin, ymin, xmax, ymax] of a north-up grid.
Box extent_of(const std::array<double, 6>& gt, int columns, int rows) {
  return {gt[0], gt[3] + rows * gt[5], gt[0] + columns * gt[1], gt[3]};
}

// The area the run covers: the AOI clipped to the DEM, or the DEM without an AOI.
Box domain_in(const Box& aoi, const Box& dem) {
  if (aoi[2] <= aoi[0] || aoi[3] <= aoi[1]) return dem;
  return {std::max(aoi[0], dem[0]), std::max(aoi[1], dem[1]), std::min(aoi[2], dem[2]), std::min(aoi[3], dem[3])};
}

Box domain_of(const formats::CaseConfig& config, const formats::Georef& georef) {
  const auto& grid = georef.dem_grid;
  return domain_in(config.terrain ? config.terrain->aoi : georef.aoi, extent_of(grid.geotransform, grid.columns, grid.rows));
}

std::string box_text(const Box& box) {
  return fmt::format("[{:.2f}, {:.2f}, {:.2f}, {:.2f}]", box[0], box[1], box[2], box[3]);
}

bool inside(const std::array<double, 4>& box, double x, double y) {
  return x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
}

std::string point_text(double x, double y) { return fmt::format("({:.2f}, {:.2f})", x, y); }

}  // namespace

mon::OutputGrid make_output_grid(const formats::CaseConfig& config, const formats::Georef& georef) {
  if (!config.terrain) throw std::invalid_argument("the output raster needs a [terrain] case");
  const RasterSampler dem(config.terrain->dem, "terrain.dem");
  std::optional<RasterSampler> failure;
  if (config.terrain->failure_surface) failure.emplace(*config.terrain->failure_surface, "terrain.failure_surface");
  const auto& gt = dem.geotransform();
  const double dem_dx = gt[1], dem_dy = -gt[5];
  const double r = config.output.raster_resolution > 0.0 ? config.output.raster_resolution : dem_dx;
  const std::array<double, 4> box = domain_of(config, georef);
  // Snap the north-west corner outwards onto DEM cell corners, then cover the box.
  const double west = gt[0] + std::floor((box[0] - gt[0]) / dem_dx + 1e-9) * dem_dx;
  const double north = gt[3] - std::floor((gt[3] - box[3]) / dem_dy + 1e-9) * dem_dy;
  mon::OutputGrid grid;
  grid.cell_size = r;
  grid.nx = std::max(1, static_cast<int>(std::ceil((box[2] - west) / r - 1e-9)));
  grid.ny = std::max(1, static_cast<int>(std::ceil((north - box[1]) / r - 1e-9)));
  grid.west = west - georef.origin[0];
  grid.north = north - georef.origin[1];
  grid.bed.resize(grid.cell_count());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double x = west + (i + 0.5) * r, y = north - (j + 0.5) * r;
      double z = dem.at(x, y);
      if (failure) z = std::fmin(z, failure->at(x, y));  // fmin: a NaN failure surface keeps the DEM
      grid.bed[grid.index(i, j)] = z;  // elevations are not shifted (formats/georef.hpp)
    }
  return grid;
}

std::vector<ResolvedSection> resolve_sections(const formats::CaseConfig& config, const std::string& crs_wkt,
                                              std::vector<Diagnostic>& problems) {
  std::vector<ResolvedSection> out;
  OGRSpatialReference case_crs;
  const bool have_case_crs = !crs_wkt.empty() && case_crs.importFromWkt(crs_wkt.c_str()) == OGRERR_NONE;
  for (std::size_t k = 0; k < config.sections.size(); ++k) {
    const auto& s = config.sections[k];
    const std::string key = "sections[" + std::to_string(k) + "] (" + s.name + ")";
    if (!s.file) {
      out.push_back({s.name, s.line, s.min_level});
      continue;
    }
    GDALAllRegister();
    DatasetPtr ds(GDALDataset::Open(s.file->c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    if (!ds) {
      problems.push_back({*s.file, 0, key + ".file", "OGR cannot open this vector file"});
      continue;
    }
    OGRLayer* layer = s.layer.empty() ? ds->GetLayer(0) : ds->GetLayerByName(s.layer.c_str());
    if (!layer) {
      problems.push_back({*s.file, 0, key + ".layer", "no layer '" + s.layer + "'"});
      continue;
    }
    const OGRSpatialReference* layer_crs = layer->GetSpatialRef();
    if (have_case_crs && (!layer_crs || !layer_crs->IsSame(&case_crs))) {
      const char* name = layer_crs ? layer_crs->GetName() : nullptr;
      problems.push_back({*s.file, 0, key + ".file",
                          std::string("CRS ") + (name ? name : "(none)") + " differs from the DEM's CRS " +
                              (case_crs.GetName() ? case_crs.GetName() : "") + ": reproject the section line"});
      continue;
    }
    ResolvedSection section{s.name, {}, s.min_level};
    for (auto& feature : *layer) {
      const OGRGeometry* geometry = feature->GetGeometryRef();
      if (!geometry) continue;
      const auto type = wkbFlatten(geometry->getGeometryType());
      if (type == wkbLineString) {
        for (const auto& p : *geometry->toLineString()) section.line.push_back({p.getX(), p.getY()});
      } else if (type == wkbMultiLineString && !geometry->toMultiLineString()->IsEmpty()) {
        for (const auto& p : *geometry->toMultiLineString()->getGeometryRef(0)) section.line.push_back({p.getX(), p.getY()});
      }
      if (!section.line.empty()) break;  // the first line feature
    }
    if (section.line.size() < 2)
      problems.push_back({*s.file, 0, key + ".file", "no line feature with two points or more"});
    else
      out.push_back(std::move(section));
  }
  return out;
}

std::vector<mon::MaterialRole> material_roles(const formats::CaseConfig& config,
                                              const std::vector<std::string>& material_names) {
  std::vector<mon::MaterialRole> roles;
  for (const auto& name : material_names) {
    const auto it = config.materials.find(name);
    if (it == config.materials.end()) roles.push_back(mon::MaterialRole::other);
    else if (it->second.model == formats::MaterialModel::newtonian) roles.push_back(mon::MaterialRole::water);
    else roles.push_back(mon::MaterialRole::slide);
  }
  return roles;
}

mon::MonitorSpec make_monitor_spec(const formats::CaseConfig& config, const std::vector<std::string>& material_names,
                                   const std::optional<formats::Georef>& georef, int dimension) {
  mon::MonitorSpec spec;
  spec.roles = material_roles(config, material_names);
  spec.wet_threshold = config.output.wet_threshold;
  const double ox = georef ? georef->origin[0] : 0.0, oy = georef ? georef->origin[1] : 0.0;
  for (const auto& p : config.probes) {
    if (dimension == 3) {
      spec.probes.push_back({p.name, {p.x - ox, p.y - oy, p.z.value_or(0.0)}, !p.z.has_value()});
    } else {
      // 2D: (x, y) is a point of the vertical plane (y up, as in the mesh), and the
      // vertical through x is a surface gauge: a 2D probe gives both series.
      spec.probes.push_back({p.name, {p.x - ox, p.y - oy, 0.0}, false});
      spec.probes.push_back({p.name, {p.x - ox, 0.0, 0.0}, true});
    }
  }
  std::vector<Diagnostic> problems;
  for (auto& s : resolve_sections(config, georef ? georef->crs_wkt : std::string(), problems)) {
    mon::SectionSpec section{s.name, {}, config.mesh.size > 0.0 ? config.mesh.size : 0.0};
    for (const auto& p : s.line) section.polyline.push_back({p[0] - ox, p[1] - oy});
    if (s.min_level) section.min_level = *s.min_level;  // elevations are not shifted (formats/georef.hpp)
    spec.sections.push_back(std::move(section));
  }
  // The run refuses bad monitor input before its first step, whoever calls this.
  for (auto& p : check_monitor_inputs(config, georef)) problems.push_back(std::move(p));
  if (!problems.empty()) throw formats::InputError(problems);
  if (dimension == 3 && georef && config.terrain) spec.grid = make_output_grid(config, *georef);
  return spec;
}

std::vector<Diagnostic> check_monitor_inputs(const formats::CaseConfig& config, const std::optional<formats::Georef>& georef) {
  std::vector<Diagnostic> problems;
  if (!config.terrain) {  // lab cases: the domain is the mesh (the run checks it)
    resolve_sections(config, georef ? georef->crs_wkt : std::string(), problems);
    return problems;
  }
  // The DEM itself gives the CRS and the extent, so this runs before prep as well.
  // Before prep (no georef: `validate`) prep's own checks (check_prep_inputs) report an
  // unreadable DEM and an AOI off the DEM, once; after it (run, post) they are reported here.
  std::optional<RasterSampler> dem;
  try {
    dem.emplace(config.terrain->dem, "terrain.dem");
  } catch (const formats::InputError& e) {
    if (georef)
      for (const auto& d : e.diagnostics()) problems.push_back(d);
    return problems;
  }
  const std::string crs = georef && !georef->crs_wkt.empty() ? georef->crs_wkt : dem->crs_wkt();
  const auto sections = resolve_sections(config, crs, problems);
  const Box extent = extent_of(dem->geotransform(), dem->nx(), dem->ny());
  const Box box = domain_in(config.terrain->aoi, extent);
  if (box[0] >= box[2] || box[1] >= box[3]) {
    // Every section and probe would be outside: the AOI is at fault, said once.
    if (georef)
      problems.push_back({config.case_file, 0, "terrain.aoi",
                          "AOI " + box_text(config.terrain->aoi) + " does not overlap the DEM " + box_text(extent)});
    return problems;
  }
  for (const auto& section : sections)
    for (std::size_t p = 0; p < section.line.size(); ++p) {
      const auto& q = section.line[p];
      if (!inside(box, q[0], q[1]))
        problems.push_back({config.case_file, 0, "sections." + section.name + ".line[" + std::to_string(p) + "]",
                            "point " + point_text(q[0], q[1]) + " is outside the domain " + box_text(box)});
    }
  for (const auto& p : config.probes) {
    const std::string key = "probes." + p.name;
    if (!inside(box, p.x, p.y)) {
      problems.push_back({config.case_file, 0, key, "point " + point_text(p.x, p.y) + " is outside the domain " + box_text(box)});
      continue;
    }
    const double ground = dem->at(p.x, p.y);
    if (p.z && !std::isnan(ground) && *p.z < ground)
      problems.push_back({config.case_file, 0, key + ".z",
                          fmt::format("probe at z = {:.2f} m is below the terrain ({:.2f} m at this point)", *p.z,
                                      ground)});
  }
  return problems;
}

std::vector<Diagnostic> check_prep_matches_case(const formats::CaseConfig& config, const formats::Georef& georef,
                                                const std::filesystem::path& georef_path) {
  std::vector<Diagnostic> problems;
  if (!config.terrain) return problems;
  const Box& aoi = config.terrain->aoi;
  bool same = true;
  for (std::size_t k = 0; k < 4; ++k) same = same && std::abs(aoi[k] - georef.aoi[k]) <= 1e-6 * std::max(1.0, std::abs(aoi[k]));
  if (!same)
    problems.push_back({config.case_file, 0, "terrain.aoi",
                        "the AOI is " + box_text(aoi) + " but " + georef_path.string() + " was prepared for " +
                            box_text(georef.aoi) + ": run `slidewave prep " + config.case_file.filename().string() +
                            "` again"});
  return problems;
}

template <int Dim>
std::vector<Diagnostic> check_monitors_in_mesh(const formats::CaseConfig& config, const mon::MonitorSpec& spec,
                                               const solver::ParticleMesh<Dim>& mesh) {
  std::vector<Diagnostic> problems;
  if (mesh.nodes.size() == 0) return problems;
  solver::Vec<Dim> lo = mesh.nodes.x.front(), hi = lo;
  for (const auto& x : mesh.nodes.x)
    for (int k = 0; k < Dim; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  const std::string box = Dim == 2 ? fmt::format("x in [{:.3f}, {:.3f}], elevation in [{:.3f}, {:.3f}]", lo[0], hi[0], lo[1], hi[1])
                                   : fmt::format("[{:.3f}, {:.3f}] x [{:.3f}, {:.3f}] x [{:.3f}, {:.3f}]", lo[0], hi[0],
                                                 lo[1], hi[1], lo[Dim - 1], hi[Dim - 1]);
  for (const auto& section : spec.sections) {
    // 2D: the vertical at the first point's x; 3D: every vertex of the polyline in plan.
    const std::size_t points = Dim == 2 ? 1 : section.polyline.size();
    for (std::size_t p = 0; p < points; ++p) {
      const auto& q = section.polyline[p];
      const bool out = q[0] < lo[0] || q[0] > hi[0] || (Dim == 3 && (q[1] < lo[1] || q[1] > hi[1]));
      if (out)
        problems.push_back({config.case_file, 0, "sections." + section.name + ".line[" + std::to_string(p) + "]",
                            fmt::format("point ({:.3f}, {:.3f}) is outside the mesh ({})", q[0], q[1], box)});
    }
  }
  for (const auto& probe : spec.probes) {
    bool out = false;
    const int checked = probe.surface_gauge ? Dim - 1 : Dim;
    for (int k = 0; k < checked; ++k) out = out || probe.position[k] < lo[k] || probe.position[k] > hi[k];
    if (out)
      problems.push_back({config.case_file, 0, "probes." + probe.name,
                          fmt::format("point is outside the mesh ({})", box)});
  }
  return problems;
}

template std::vector<Diagnostic> check_monitors_in_mesh<2>(const formats::CaseConfig&, const mon::MonitorSpec&,
                                                           const solver::ParticleMesh<2>&);
template std::vector<Diagnostic> check_monitors_in_mesh<3>(const formats::CaseConfig&, const mon::MonitorSpec&,
                                                           const solver::ParticleMesh<3>&);

}  // namespace slidewave::postproc
