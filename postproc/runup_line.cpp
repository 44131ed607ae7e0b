#include "postproc/runup_line.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "postproc/gdal_handles.hpp"
#include "postproc/maps.hpp"

namespace slidewave::postproc {

namespace mon = solver::monitors;

namespace {

// A labelled in-memory raster polygonized into an in-memory layer (field "label").
DatasetPtr polygonize(const mon::OutputGrid& grid, const formats::Georef& georef, const std::vector<std::int32_t>& labels,
                      const OGRSpatialReference* srs) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  DatasetPtr raster(mem->Create("", grid.nx, grid.ny, 1, GDT_Int32, nullptr));
  auto gt = crs_geotransform(grid, georef);
  raster->SetGeoTransform(gt.data());
  GDALRasterBand* band = raster->GetRasterBand(1);
  std::vector<std::int32_t> data = labels;
  if (band->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, data.data(), grid.nx, grid.ny, GDT_Int32, 0, 0) != CE_None)
    throw std::runtime_error("runup line: cannot fill the mask raster");
  band->SetNoDataValue(0);  // label 0 (dry) makes no polygon
  GDALDriver* vector_mem = GetGDALDriverManager()->GetDriverByName("Memory");
  DatasetPtr vectors(vector_mem->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  OGRLayer* layer = vectors->CreateLayer("polygons", srs ? srs->Clone() : nullptr, wkbPolygon, nullptr);
  OGRFieldDefn field("label", OFTInteger);
  layer->CreateField(&field);
  if (GDALPolygonize(band, band->GetMaskBand(), layer, 0, nullptr, nullptr, nullptr) != CE_None)
    throw std::runtime_error("runup line: GDALPolygonize failed");
  return vectors;
}

}  // namespace

void write_runup_geojson(const std::filesystem::path& path, const mon::EnvelopeMaps& maps, const formats::Georef& georef) {
  GDALAllRegister();
  const mon::OutputGrid& grid = maps.grid;
  OGRSpatialReference srs;
  const bool have_srs = !georef.crs_wkt.empty() && srs.importFromWkt(georef.crs_wkt.c_str()) == OGRERR_NONE;
  if (have_srs) srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);

  std::vector<std::int32_t> inundated(grid.cell_count(), 0), ever_wet(grid.cell_count(), 0);
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const bool wet = !std::isnan(maps.h_max[c]);
    ever_wet[c] = wet ? 1 : 0;
    inundated[c] = (wet && !(maps.initial_h[c] > maps.wet_threshold)) ? 1 : 0;
  }
  DatasetPtr flooded = polygonize(grid, georef, inundated, have_srs ? &srs : nullptr);
  DatasetPtr wetted = polygonize(grid, georef, ever_wet, have_srs ? &srs : nullptr);

  GDALDriver* geojson = GetGDALDriverManager()->GetDriverByName("GeoJSON");
  if (!geojson) throw std::runtime_error("GDAL has no GeoJSON driver");
  // The GeoJSON driver refuses to replace a file, even the empty one reserved by the
  // atomic writer: remove it first (the name stays ours, it is unique to this write).
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  DatasetPtr out(geojson->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!out) throw std::runtime_error("GDAL cannot create " + path.string());
  CPLStringList layer_options;
  layer_options.SetNameValue("COORDINATE_PRECISION", "3");
  layer_options.SetNameValue("WRITE_NAME", "NO");
  OGRLayer* layer = out->CreateLayer("runup", have_srs ? &srs : nullptr, wkbUnknown, layer_options.List());
  if (!layer) throw std::runtime_error("GDAL cannot create the runup layer in " + path.string());
  OGRFieldDefn kind("kind", OFTString), area("area_m2", OFTReal), eta("eta_max", OFTReal);
  layer->CreateField(&kind);
  layer->CreateField(&area);
  layer->CreateField(&eta);

  // Highest eta_max of the cells whose centre falls in a polygon (by rasterized label).
  const auto gt = crs_geotransform(grid, georef);
  auto max_eta_in = [&](const OGRPolygon* polygon) {
    double best = mon::kNaN;
    OGREnvelope box;
    polygon->getEnvelope(&box);
    const auto [i0, i1] = grid.columns_between(box.MinX - georef.origin[0], box.MaxX - georef.origin[0]);
    const auto [j0, j1] = grid.rows_between(box.MinY - georef.origin[1], box.MaxY - georef.origin[1]);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = grid.index(i, j);
        if (!inundated[c]) continue;
        OGRPoint centre(gt[0] + (i + 0.5) * gt[1], gt[3] + (j + 0.5) * gt[5]);
        if (polygon->Contains(&centre)) best = std::fmax(best, maps.eta_max[c]);
      }
    return best;
  };

  for (auto& feature : *flooded->GetLayer(0)) {
    const OGRGeometry* geometry = feature->GetGeometryRef();
    if (!geometry || wkbFlatten(geometry->getGeometryType()) != wkbPolygon) continue;
    OGRFeature f(layer->GetLayerDefn());
    f.SetField("kind", "inundated");
    f.SetField("area_m2", geometry->toPolygon()->get_Area());
    const double top = max_eta_in(geometry->toPolygon());
    if (!std::isnan(top)) f.SetField("eta_max", top);
    f.SetGeometry(geometry);
    if (layer->CreateFeature(&f) != OGRERR_NONE) throw std::runtime_error("cannot write " + path.string());
  }
  for (auto& feature : *wetted->GetLayer(0)) {
    const OGRGeometry* geometry = feature->GetGeometryRef();
    if (!geometry || wkbFlatten(geometry->getGeometryType()) != wkbPolygon) continue;
    const OGRLinearRing* ring = geometry->toPolygon()->getExteriorRing();
    if (!ring) continue;
    OGRLineString line;
    line.addSubLineString(ring);
    OGRFeature f(layer->GetLayerDefn());
    f.SetField("kind", "runup_line");
    f.SetField("area_m2", geometry->toPolygon()->get_Area());
    f.SetGeometry(&line);
    if (layer->CreateFeature(&f) != OGRERR_NONE) throw std::runtime_error("cannot write " + path.string());
  }
}

}  // namespace slidewave::postproc
