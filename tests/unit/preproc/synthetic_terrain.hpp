// A small synthetic real-terrain case for the prep tests, written to a temporary folder:
// a straight V-shaped valley (flanks at slope 0.5) rising 1 % upstream (+x), a dam across it,
// a lake at 150 m behind the dam and an elliptic-paraboloid slide on the north flank, in
// WGS 84 / UTM 33N. Every input can be spoilt to exercise one check.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "formats/case_config.hpp"

namespace slidewave::preproc::testing {

// The bytes of a file ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SyntheticTerrain {
  static constexpr double x0 = 500000.0, y0 = 5000000.0;  // raster's lower-left corner
  static constexpr double cell = 10.0;
  static constexpr int columns = 120, rows = 100;         // 1200 m x 1000 m
  static constexpr double valley_y = y0 + 500.0;          // valley axis
  static constexpr double bed = 100.0, level = 150.0, crest = 160.0;
  static constexpr double dam_x = x0 + 200.0;             // dam: x in [dam_x, dam_x + 30]
  static constexpr double slide_x = x0 + 700.0, slide_y = valley_y + 120.0;
  static constexpr double slide_a = 250.0, slide_b = 120.0, slide_depth = 40.0;

  static double dem(double x, double y) { return bed + 0.5 * std::abs(y - valley_y) + 0.01 * (x - x0); }
  static double slide_thickness(double x, double y) {
    const double q = 1.0 - std::pow((x - slide_x) / slide_a, 2) - std::pow((y - slide_y) / slide_b, 2);
    return q > 0 ? slide_depth * q : 0.0;
  }

  std::filesystem::path dir;
  int dem_epsg = 32633, failure_epsg = 32633;
  std::function<double(double, double)> failure = [](double x, double y) { return dem(x, y) - slide_thickness(x, y); };
  std::function<double(double, double)> dem_values = dem;
  std::array<double, 2> failure_origin{x0, y0};     // lower-left corner of the failure raster
  std::array<double, 4> dam_box{dam_x, valley_y - 200.0, dam_x + 30.0, valley_y + 200.0};
  formats::CaseConfig config;

  explicit SyntheticTerrain(const std::string& name) {
    // One folder per process: other worktrees' test runs share /tmp.
    dir = std::filesystem::temp_directory_path() /
          ("slidewave_synthetic_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    config.case_file = dir / "case.toml";
    config.case_dir = dir;
    config.info.name = name;
    formats::TerrainSection terrain;
    terrain.dem = dir / "dem.tif";
    terrain.failure_surface = dir / "failure_surface.tif";
    terrain.aoi = {x0 + 50.0, y0 + 50.0, x0 + 1150.0, y0 + 950.0};
    config.terrain = terrain;
    config.reservoir = formats::ReservoirSection{level, {x0 + 800.0, valley_y}};
    config.dam = formats::DamSection{dir / "dam.geojson", crest};
    config.mesh.size = 40.0;
    config.mesh.part_size = {{"landslide", 20.0}, {"water", 20.0}, {"terrain", 60.0}};
    config.mesh.growth = 1.3;
  }

  // Writes the rasters and the footprint as currently configured.
  void write() const {
    write_raster(dir / "dem.tif", dem_values, {x0, y0}, dem_epsg);
    write_raster(dir / "failure_surface.tif", failure, failure_origin, failure_epsg);
    std::ofstream f(dir / "dam.geojson");
    f << R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::)"
      << dem_epsg << R"("}}, "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[)"
      << "[" << dam_box[0] << "," << dam_box[1] << "],[" << dam_box[2] << "," << dam_box[1] << "],[" << dam_box[2] << ","
      << dam_box[3] << "],[" << dam_box[0] << "," << dam_box[3] << "],[" << dam_box[0] << "," << dam_box[1] << "]"
      << "]]}}]}\n";
  }

  // Raster volumes of the analytic shapes (exact integrals, for orientation only).
  static void write_raster(const std::filesystem::path& path, const std::function<double(double, double)>& z,
                           std::array<double, 2> lower_left, int epsg) {
    GDALAllRegister();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
    GDALDataset* ds = driver->Create(path.string().c_str(), columns, rows, 1, GDT_Float32, nullptr);
    const double top = lower_left[1] + rows * cell;
    double gt[6] = {lower_left[0], cell, 0.0, top, 0.0, -cell};
    ds->SetGeoTransform(gt);
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
    std::vector<float> values(static_cast<std::size_t>(columns) * rows);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c)
        values[static_cast<std::size_t>(r) * columns + c] =
            static_cast<float>(z(lower_left[0] + (c + 0.5) * cell, top - (r + 0.5) * cell));
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(-9999.0);
    if (band->RasterIO(GF_Write, 0, 0, columns, rows, values.data(), columns, rows, GDT_Float32, 0, 0) != CE_None)
      throw std::runtime_error("cannot write " + path.string());
    GDALClose(ds);
  }
};

}  // namespace slidewave::preproc::testing
