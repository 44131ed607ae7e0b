#include "postproc/raster_sampler.hpp"

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "formats/errors.hpp"
#include "postproc/gdal_handles.hpp"

namespace slidewave::postproc {

RasterSampler::RasterSampler(const std::filesystem::path& path, const std::string& key) {
  GDALAllRegister();
  DatasetPtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw formats::InputError(formats::Diagnostic{path, 0, key, "GDAL cannot open this raster"});
  nx_ = ds->GetRasterXSize();
  ny_ = ds->GetRasterYSize();
  if (ds->GetGeoTransform(gt_.data()) != CE_None || gt_[2] != 0.0 || gt_[4] != 0.0)
    throw formats::InputError(formats::Diagnostic{path, 0, key, "needs a north-up geotransform"});
  if (const char* wkt = ds->GetProjectionRef()) wkt_ = wkt;
  GDALRasterBand* band = ds->GetRasterBand(1);
  values_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  if (band->RasterIO(GF_Read, 0, 0, nx_, ny_, values_.data(), nx_, ny_, GDT_Float64, 0, 0) != CE_None)
    throw formats::InputError(formats::Diagnostic{path, 0, key, "cannot read band 1"});
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  if (has_nodata)
    for (double& v : values_)
      if (v == nodata) v = std::numeric_limits<double>::quiet_NaN();
}

double RasterSampler::at(double x, double y) const {
  // Position in cell-centre units: centre of cell (i, j) is at (i, j).
  const double u = (x - gt_[0]) / gt_[1] - 0.5;
  const double v = (y - gt_[3]) / gt_[5] - 0.5;
  if (u < -0.5 || v < -0.5 || u > nx_ - 0.5 || v > ny_ - 0.5) return std::numeric_limits<double>::quiet_NaN();
  const int i0 = std::clamp(static_cast<int>(std::floor(u)), 0, std::max(nx_ - 2, 0));
  const int j0 = std::clamp(static_cast<int>(std::floor(v)), 0, std::max(ny_ - 2, 0));
  const int i1 = std::min(i0 + 1, nx_ - 1), j1 = std::min(j0 + 1, ny_ - 1);
  const double fu = std::clamp(u - i0, 0.0, 1.0), fv = std::clamp(v - j0, 0.0, 1.0);
  auto value = [&](int i, int j) { return values_[static_cast<std::size_t>(j) * nx_ + i]; };
  return (1 - fv) * ((1 - fu) * value(i0, j0) + fu * value(i1, j0)) + fv * ((1 - fu) * value(i0, j1) + fu * value(i1, j1));
}

}  // namespace slidewave::postproc
