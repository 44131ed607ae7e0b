#include "postproc/maps.hpp"

#include <gdal_priv.h>

#include "postproc/gdal_handles.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace slidewave::postproc {

namespace mon = solver::monitors;

std::vector<MapLayer> map_layers(const mon::EnvelopeMaps& maps) {
  const std::size_t n = maps.grid.cell_count();
  std::vector<double> deposit(n, mon::kNaN), change(n, mon::kNaN);
  for (std::size_t c = 0; c < n; ++c) {
    const double initial = maps.slide_h_initial[c], final_h = maps.slide_h_final[c];
    if (final_h > maps.wet_threshold) deposit[c] = final_h;
    // The bed moved where the slide was or came to be: the surface of slide on bed changed by
    // the difference of the slide thicknesses.
    if (initial > maps.wet_threshold || final_h > maps.wet_threshold || !std::isnan(maps.slide_h_max[c]))
      change[c] = final_h - initial;
  }
  return {
      {"eta_max", "m", "maximum water-surface elevation (runup envelope)", maps.eta_max},
      {"h_max", "m", "maximum water depth", maps.h_max},
      {"speed_max", "m s-1", "maximum water speed", maps.speed_max},
      {"arrival_time", "s", "first time the water depth exceeded wet_threshold, since release", maps.arrival_time},
      {"slide_h_max", "m", "maximum slide thickness", maps.slide_h_max},
      {"deposit_thickness", "m", "final slide thickness (deposit)", std::move(deposit)},
      {"bed_change", "m", "change of the bed surface: final minus initial slide thickness", std::move(change)},
  };
}

std::array<double, 6> crs_geotransform(const mon::OutputGrid& grid, const formats::Georef& georef) {
  return {grid.west + georef.origin[0], grid.cell_size, 0.0, grid.north + georef.origin[1], 0.0, -grid.cell_size};
}

void write_geotiff(const std::filesystem::path& path, const mon::OutputGrid& grid, const formats::Georef& georef,
                   const MapLayer& layer) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw std::runtime_error("GDAL has no GTiff driver");
  CPLStringList options;
  options.SetNameValue("COMPRESS", "DEFLATE");
  options.SetNameValue("TILED", "YES");
  options.SetNameValue("BLOCKXSIZE", "256");
  options.SetNameValue("BLOCKYSIZE", "256");
  options.SetNameValue("PREDICTOR", "3");  // floating-point predictor: smaller maps
  DatasetPtr ds(driver->Create(path.c_str(), grid.nx, grid.ny, 1, GDT_Float32, options.List()));
  if (!ds) throw std::runtime_error("GDAL cannot create " + path.string());
  auto gt = crs_geotransform(grid, georef);
  ds->SetGeoTransform(gt.data());
  if (!georef.crs_wkt.empty()) {
    OGRSpatialReference srs;
    srs.importFromWkt(georef.crs_wkt.c_str());
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(kNoData);
  band->SetDescription(layer.description.c_str());
  band->SetUnitType(layer.units.c_str());
  ds->SetMetadataItem("slidewave_quantity", layer.name.c_str());
  std::vector<float> data(layer.values.size());
  for (std::size_t c = 0; c < data.size(); ++c)
    data[c] = std::isnan(layer.values[c]) ? static_cast<float>(kNoData) : static_cast<float>(layer.values[c]);
  if (band->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, data.data(), grid.nx, grid.ny, GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("GDAL cannot write " + path.string());
  ds->FlushCache(true);
  ds.reset();
}

}  // namespace slidewave::postproc
