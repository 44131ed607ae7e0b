// A single-band raster held in memory and sampled at CRS coordinates (bilinear between cell
// centres; NaN on nodata or outside). Used to put the terrain on the output raster and to
// check probes against the terrain.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace slidewave::postproc {

class RasterSampler {
 public:
  // Reads band 1 of `path`; throws formats::InputError naming the file (and `key`, the case
  // key that gave the path, when given) when GDAL cannot.
  explicit RasterSampler(const std::filesystem::path& path, const std::string& key = "");

  double at(double x, double y) const;  // bilinear; NaN outside or next to nodata
  const std::array<double, 6>& geotransform() const { return gt_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  const std::string& crs_wkt() const { return wkt_; }

 private:
  std::array<double, 6> gt_{};
  int nx_ = 0, ny_ = 0;
  std::vector<double> values_;  // row-major, NaN at nodata
  std::string wkt_;
};

}  // namespace slidewave::postproc
