#include "preproc/terrain_inputs.hpp"

#include <fmt/format.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace slidewave::preproc {
namespace {

using formats::Diagnostic;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

Dataset open_raster(const std::filesystem::path& path, const std::string& key, std::vector<Diagnostic>& problems) {
  if (!std::filesystem::is_regular_file(path)) {
    problems.push_back({path, 0, key, "file not found"});
    return nullptr;
  }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  Dataset ds(GDALDataset::Open(path.string().c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  CPLPopErrorHandler();
  if (!ds) problems.push_back({path, 0, key, "GDAL cannot open it as a raster"});
  return ds;
}

// The CRS must be projected and metric: the solver works in metres, and DESIGN asks users to
// reproject rather than have prep guess a projection for them.
bool check_projected_metric(const OGRSpatialReference* srs, const std::filesystem::path& path, const std::string& key,
                            std::vector<Diagnostic>& problems) {
  if (!srs || srs->IsEmpty()) {
    problems.push_back({path, 0, key, "has no CRS: assign its projected CRS (e.g. gdal_edit.py -a_srs EPSG:32633)"});
    return false;
  }
  if (srs->IsGeographic()) {
    problems.push_back({path, 0, key,
                        fmt::format("CRS \"{}\" is geographic (degrees): reproject to a projected CRS in metres, "
                                    "e.g. gdalwarp -t_srs EPSG:326xx (UTM)",
                                    srs->GetName() ? srs->GetName() : "?")});
    return false;
  }
  if (!srs->IsProjected() || std::abs(srs->GetLinearUnits() - 1.0) > 1e-9) {
    problems.push_back({path, 0, key, "CRS must be projected with metre units"});
    return false;
  }
  return true;
}

std::array<double, 4> raster_extent(GDALDataset& ds) {
  double gt[6];
  ds.GetGeoTransform(gt);
  const double x0 = gt[0], x1 = gt[0] + gt[1] * ds.GetRasterXSize();
  const double y0 = gt[3], y1 = gt[3] + gt[5] * ds.GetRasterYSize();
  return {std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)};
}

bool covers(const std::array<double, 4>& extent, const std::array<double, 4>& aoi) {
  return extent[0] <= aoi[0] && extent[1] <= aoi[1] && extent[2] >= aoi[2] && extent[3] >= aoi[3];
}

std::string extent_text(const std::array<double, 4>& e) {
  return fmt::format("[{:.1f}, {:.1f}, {:.1f}, {:.1f}]", e[0], e[1], e[2], e[3]);
}

// Reads the cells of `ds` that cover the AOI (plus one cell of margin where available).
ElevationGrid read_dem_window(GDALDataset& ds, const std::array<double, 4>& aoi) {
  double gt[6];
  ds.GetGeoTransform(gt);
  const int nx = ds.GetRasterXSize(), ny = ds.GetRasterYSize();
  const int c0 = std::max(0, static_cast<int>(std::floor((aoi[0] - gt[0]) / gt[1] + 1e-9)) - 1);
  const int c1 = std::min(nx, static_cast<int>(std::ceil((aoi[2] - gt[0]) / gt[1] - 1e-9)) + 1);
  const int r0 = std::max(0, static_cast<int>(std::floor((aoi[3] - gt[3]) / gt[5] + 1e-9)) - 1);
  const int r1 = std::min(ny, static_cast<int>(std::ceil((aoi[1] - gt[3]) / gt[5] - 1e-9)) + 1);
  ElevationGrid g;
  g.grid.columns = c1 - c0;
  g.grid.rows = r1 - r0;
  g.grid.geotransform = {gt[0] + c0 * gt[1], gt[1], 0.0, gt[3] + r0 * gt[5], 0.0, gt[5]};
  g.values.resize(static_cast<std::size_t>(g.grid.columns) * g.grid.rows);
  GDALRasterBand* band = ds.GetRasterBand(1);
  if (band->RasterIO(GF_Read, c0, r0, g.grid.columns, g.grid.rows, g.values.data(), g.grid.columns, g.grid.rows,
                     GDT_Float64, 0, 0) != CE_None)
    throw std::runtime_error("cannot read raster " + std::string(ds.GetDescription()));
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (double& v : g.values)
    if ((has_nodata && v == nodata) || !std::isfinite(v)) v = nan;
  return g;
}

// Resamples `ds` onto `target`'s grid with GDALWarp (bilinear), NaN where it has no data.
ElevationGrid warp_onto(GDALDataset& ds, const ElevationGrid& target, const std::string& wkt) {
  const auto& gt = target.grid.geotransform;
  const double xmin = gt[0], xmax = gt[0] + gt[1] * target.grid.columns;
  const double ymax = gt[3], ymin = gt[3] + gt[5] * target.grid.rows;
  std::vector<std::string> args = {"-of", "MEM", "-r", "bilinear", "-ot", "Float64", "-dstnodata", "nan",
                                   "-te", fmt::format("{:.17g}", xmin), fmt::format("{:.17g}", ymin),
                                   fmt::format("{:.17g}", xmax), fmt::format("{:.17g}", ymax),
                                   "-ts", std::to_string(target.grid.columns), std::to_string(target.grid.rows),
                                   "-t_srs", wkt};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* options = GDALWarpAppOptionsNew(argv.data(), nullptr);
  GDALDatasetH source = GDALDataset::ToHandle(&ds);
  int usage_error = 0;
  Dataset warped(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &source, options, &usage_error)));
  GDALWarpAppOptionsFree(options);
  if (!warped) throw std::runtime_error("GDALWarp failed on " + std::string(ds.GetDescription()));
  ElevationGrid g;
  g.grid = target.grid;
  g.values.resize(target.values.size());
  if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, g.grid.columns, g.grid.rows, g.values.data(), g.grid.columns,
                                         g.grid.rows, GDT_Float64, 0, 0) != CE_None)
    throw std::runtime_error("cannot read the warped raster");
  int has_nodata = 0;
  const double nodata = ds.GetRasterBand(1)->GetNoDataValue(&has_nodata);
  for (double& v : g.values)
    if ((has_nodata && v == nodata) || !std::isfinite(v)) v = nan;
  return g;
}

bool same_grid(GDALDataset& a, GDALDataset& b) {
  double ga[6], gb[6];
  a.GetGeoTransform(ga);
  b.GetGeoTransform(gb);
  for (int i = 0; i < 6; ++i)
    if (std::abs(ga[i] - gb[i]) > 1e-6 * std::max(1.0, std::abs(ga[i]))) return false;
  return true;
}

// Counts the nodata cells whose centre lies inside the AOI; reports the first one.
void check_no_nodata(const ElevationGrid& g, const std::array<double, 4>& aoi, const std::filesystem::path& path,
                     const std::string& key, std::vector<Diagnostic>& problems) {
  std::size_t count = 0;
  std::array<double, 2> first{};
  for (int r = 0; r < g.grid.rows; ++r)
    for (int c = 0; c < g.grid.columns; ++c) {
      const auto p = g.centre(c, r);
      if (p[0] < aoi[0] || p[0] > aoi[2] || p[1] < aoi[1] || p[1] > aoi[3] || !std::isnan(g.at(c, r))) continue;
      if (count++ == 0) first = p;
    }
  if (count > 0)
    problems.push_back({path, 0, key,
                        fmt::format("{} nodata cells inside the AOI (first at x = {:.1f}, y = {:.1f}): fill them "
                                    "(gdal_fillnodata.py) or shrink terrain.aoi",
                                    count, first[0], first[1])});
}

std::vector<Ring> read_footprint(const std::filesystem::path& path, const OGRSpatialReference& dem_srs,
                                 std::vector<Diagnostic>& problems) {
  if (!std::filesystem::is_regular_file(path)) {
    problems.push_back({path, 0, "dam.footprint", "file not found"});
    return {};
  }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  std::unique_ptr<GDALDataset, DatasetCloser> ds(GDALDataset::Open(path.string().c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  CPLPopErrorHandler();
  if (!ds || ds->GetLayerCount() == 0) {
    problems.push_back({path, 0, "dam.footprint", "GDAL/OGR cannot open it as a vector file with a layer"});
    return {};
  }
  OGRLayer* layer = ds->GetLayer(0);
  if (const OGRSpatialReference* srs = layer->GetSpatialRef(); srs && !srs->IsSame(&dem_srs)) {
    problems.push_back({path, 0, "dam.footprint",
                        fmt::format("CRS \"{}\" differs from the DEM's \"{}\": reproject it (ogr2ogr -t_srs)",
                                    srs->GetName() ? srs->GetName() : "?", dem_srs.GetName() ? dem_srs.GetName() : "?")});
    return {};
  }
  std::vector<Ring> rings;
  layer->ResetReading();
  while (OGRFeature* feature = layer->GetNextFeature()) {
    const OGRGeometry* geometry = feature->GetGeometryRef();
    auto add_polygon = [&](const OGRPolygon* polygon) {
      const OGRLinearRing* ring = polygon->getExteriorRing();
      if (!ring) return;
      Ring r;
      for (int i = 0; i < ring->getNumPoints(); ++i) r.push_back({ring->getX(i), ring->getY(i)});
      if (r.size() > 1 && r.front() == r.back()) r.pop_back();
      if (r.size() >= 3) rings.push_back(std::move(r));
    };
    if (geometry) {
      const auto type = wkbFlatten(geometry->getGeometryType());
      if (type == wkbPolygon) {
        add_polygon(geometry->toPolygon());
      } else if (type == wkbMultiPolygon) {
        for (const OGRPolygon* polygon : geometry->toMultiPolygon()) add_polygon(polygon);
      }
    }
    OGRFeature::DestroyFeature(feature);
  }
  if (rings.empty()) problems.push_back({path, 0, "dam.footprint", "holds no polygon"});
  return rings;
}

}  // namespace

double ElevationGrid::sample(double x, double y) const {
  const double u = std::clamp((x - grid.geotransform[0]) / cell_width() - 0.5, 0.0, grid.columns - 1.0);
  const double v = std::clamp((grid.geotransform[3] - y) / cell_height() - 0.5, 0.0, grid.rows - 1.0);
  const int c = std::min(static_cast<int>(u), grid.columns - 2), r = std::min(static_cast<int>(v), grid.rows - 2);
  const double fu = u - c, fv = v - r;
  return (1 - fu) * (1 - fv) * at(c, r) + fu * (1 - fv) * at(c + 1, r) + (1 - fu) * fv * at(c, r + 1) +
         fu * fv * at(c + 1, r + 1);
}

bool inside_rings(const std::vector<Ring>& rings, double x, double y) {
  bool inside = false;
  for (const auto& ring : rings)
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const auto& a = ring[i];
      const auto& b = ring[j];
      if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
    }
  return inside;
}

namespace {

// The DEM and the slide raster each overlap the AOI (else the AOI is at fault, likely in
// another CRS) and cover it.
void check_rasters_cover_aoi(const formats::CaseConfig& config, GDALDataset& dem, GDALDataset& slide,
                             const std::filesystem::path& slide_path, const std::string& slide_key,
                             std::vector<Diagnostic>& problems) {
  const auto& aoi = config.terrain->aoi;
  const auto dem_extent = raster_extent(dem), slide_extent = raster_extent(slide);
  const bool dem_meets_aoi = dem_extent[0] < aoi[2] && dem_extent[2] > aoi[0] && dem_extent[1] < aoi[3] && dem_extent[3] > aoi[1];
  const bool slide_meets_aoi =
      slide_extent[0] < aoi[2] && slide_extent[2] > aoi[0] && slide_extent[1] < aoi[3] && slide_extent[3] > aoi[1];
  if (!dem_meets_aoi || !slide_meets_aoi) {
    problems.push_back({config.case_file, 0, "terrain.aoi",
                        fmt::format("empty intersection: AOI {} does not overlap the {} (extent {}); "
                                    "is the AOI given in the rasters' CRS?",
                                    extent_text(aoi), !dem_meets_aoi ? "DEM" : slide_key.substr(8),
                                    extent_text(!dem_meets_aoi ? dem_extent : slide_extent))});
    return;
  }
  if (!covers(dem_extent, aoi))
    problems.push_back({config.terrain->dem, 0, "terrain.dem",
                        fmt::format("does not cover the AOI {}: its extent is {}", extent_text(aoi), extent_text(dem_extent))});
  if (!covers(slide_extent, aoi))
    problems.push_back({slide_path, 0, slide_key,
                        fmt::format("does not cover the AOI {}: its extent is {}", extent_text(aoi), extent_text(slide_extent))});
}

// georef.json's content: the DEM's CRS, the AOI, the local origin and the DEM cells read.
formats::Georef georef_of(const OGRSpatialReference& dem_srs, const std::string& crs_wkt, const std::array<double, 4>& aoi,
                          const formats::GridDefinition& dem_grid, const std::filesystem::path& dem) {
  formats::Georef g;
  g.crs_wkt = crs_wkt;
  g.crs_name = dem_srs.GetName() ? dem_srs.GetName() : "";
  const char* authority = dem_srs.GetAuthorityName(nullptr);
  const char* code = dem_srs.GetAuthorityCode(nullptr);
  g.epsg = authority && code && std::string(authority) == "EPSG" ? std::atoi(code) : 0;
  g.aoi = aoi;
  g.origin = formats::round_origin(aoi);
  g.dem_grid = dem_grid;
  g.dem = dem.filename().string();
  return g;
}

// The dam's footprint rings in the DEM's CRS; none (and a problem) when a vertex lies outside the AOI.
std::vector<Ring> dam_footprint(const formats::DamSection& dam, const OGRSpatialReference& dem_srs,
                                const std::array<double, 4>& aoi, std::vector<Diagnostic>& problems) {
  auto rings = read_footprint(dam.footprint, dem_srs, problems);
  for (const auto& ring : rings)
    for (const auto& p : ring)
      if (p[0] <= aoi[0] || p[0] >= aoi[2] || p[1] <= aoi[1] || p[1] >= aoi[3]) {
        problems.push_back({dam.footprint, 0, "dam.footprint",
                            fmt::format("lies (partly) outside the AOI {}: vertex x = {:.1f}, y = {:.1f}; the dam "
                                        "must lie inside terrain.aoi",
                                        extent_text(aoi), p[0], p[1])});
        return {};
      }
  return rings;
}

}  // namespace

TerrainInputs load_terrain_inputs(const formats::CaseConfig& config, std::vector<Diagnostic>& problems) {
  GDALAllRegister();
  TerrainInputs in;
  const auto& terrain = *config.terrain;
  const auto& aoi = terrain.aoi;
  const std::size_t problems_before = problems.size();
  if (!(aoi[0] < aoi[2] && aoi[1] < aoi[3])) {
    problems.push_back({config.case_file, 0, "terrain.aoi",
                        fmt::format("must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax (got {})",
                                    extent_text(aoi))});
    return in;
  }
  Dataset dem = open_raster(terrain.dem, "terrain.dem", problems);
  const bool thickness = !terrain.failure_surface.has_value();
  if (!terrain.failure_surface && !terrain.slide_thickness) {
    problems.push_back({config.case_file, 0, "terrain.failure_surface",
                        "missing: give the sliding surface (failure_surface) or a slide_thickness raster"});
    return in;
  }
  const auto slide_path = thickness ? *terrain.slide_thickness : *terrain.failure_surface;
  const std::string slide_key = thickness ? "terrain.slide_thickness" : "terrain.failure_surface";
  Dataset slide = open_raster(slide_path, slide_key, problems);
  if (!dem || !slide) return in;

  const OGRSpatialReference* dem_srs = dem->GetSpatialRef();
  const OGRSpatialReference* slide_srs = slide->GetSpatialRef();
  if (!check_projected_metric(dem_srs, terrain.dem, "terrain.dem", problems)) return in;
  if (!slide_srs || slide_srs->IsEmpty() || !slide_srs->IsSame(dem_srs)) {
    problems.push_back({slide_path, 0, slide_key,
                        fmt::format("CRS \"{}\" differs from the DEM's \"{}\": reproject it onto the DEM's CRS",
                                    slide_srs && slide_srs->GetName() ? slide_srs->GetName() : "none",
                                    dem_srs->GetName() ? dem_srs->GetName() : "?")});
    return in;
  }
  double gt[6];
  dem->GetGeoTransform(gt);
  if (gt[2] != 0.0 || gt[4] != 0.0 || gt[1] <= 0.0 || gt[5] >= 0.0) {
    problems.push_back({terrain.dem, 0, "terrain.dem", "must be north-up (no rotation): gdalwarp it first"});
    return in;
  }
  check_rasters_cover_aoi(config, *dem, *slide, slide_path, slide_key, problems);
  if (problems.size() > problems_before) return in;

  in.dem = read_dem_window(*dem, aoi);
  char* wkt = nullptr;
  const char* wkt_options[] = {"FORMAT=WKT2_2019", nullptr};
  dem_srs->exportToWkt(&wkt, wkt_options);
  const std::string crs_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  in.failure = same_grid(*dem, *slide) ? read_dem_window(*slide, aoi) : warp_onto(*slide, in.dem, crs_wkt);
  const std::size_t before_nodata = problems.size();
  check_no_nodata(in.dem, aoi, terrain.dem, "terrain.dem", problems);
  check_no_nodata(in.failure, aoi, slide_path, slide_key, problems);
  in.rasters_ready = problems.size() == before_nodata;
  if (thickness)
    for (std::size_t i = 0; i < in.failure.values.size(); ++i) in.failure.values[i] = in.dem.values[i] - in.failure.values[i];

  in.georef = georef_of(*dem_srs, crs_wkt, aoi, in.dem.grid, terrain.dem);
  if (config.dam) in.dam = dam_footprint(*config.dam, *dem_srs, aoi, problems);
  return in;
}

}  // namespace slidewave::preproc
