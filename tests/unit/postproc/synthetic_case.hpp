// A small synthetic terrain case on disk, as prep and run would leave it: a DEM GeoTIFF in
// UTM 11N (a V-shaped valley), build/georef.json with a local origin, and run/monitors.h5 +
// run/envelopes.h5 from the solver monitors sampling a block of water that moves east at
// 2 m/s for 20 s through a section, over a slide block that thins.
#pragma once

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "formats/case_config.hpp"
#include "formats/georef.hpp"
#include "postproc/gdal_handles.hpp"
#include "postproc/run_setup.hpp"
#include "solver/monitors/envelope_file.hpp"
#include "solver/monitors/run_monitors.hpp"
#include "solver/output/snapshot.hpp"
#include "../monitors/synthetic_mesh.hpp"

namespace slidewave::postproc::testing {

namespace fs = std::filesystem;

// DEM: 100 x 80 cells of 10 m, north-west corner (385000, 3801000); z = 90 + 0.1 |x - 385500|.
inline constexpr double kWest = 385000.0, kNorth = 3801000.0, kCell = 10.0;
inline constexpr int kNx = 100, kNy = 80;
inline constexpr double kOriginX = 385500.0, kOriginY = 3800600.0;  // local origin
inline constexpr double kSpeed = 2.0, kDuration = 20.0, kDt = 0.1;

inline std::string utm11n_wkt() {
  OGRSpatialReference srs;
  srs.importFromEPSG(32611);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string text = wkt;
  CPLFree(wkt);
  return text;
}

inline double dem_elevation(double x) { return 90.0 + 0.1 * std::abs(x - kOriginX); }

// The DEM, or (lowering > 0) a failure surface that lowers it by `lowering` metres under
// the slide's initial footprint (local x in [-60, -20], y in [60, 100]).
inline void write_dem(const fs::path& path, double lowering = 0.0) {
  GDALAllRegister();
  DatasetPtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), kNx, kNy, 1, GDT_Float32, nullptr));
  double gt[6] = {kWest, kCell, 0, kNorth, 0, -kCell};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32611);
  ds->SetSpatialRef(&srs);
  std::vector<float> z(static_cast<std::size_t>(kNx) * kNy);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const double x = kWest + (i + 0.5) * kCell - kOriginX, y = kNorth - (j + 0.5) * kCell - kOriginY;
      const bool under_slide = x > -60 && x < -20 && y > 60 && y < 100;
      z[static_cast<std::size_t>(j) * kNx + i] =
          static_cast<float>(dem_elevation(x + kOriginX) - (under_slide ? lowering : 0.0));
    }
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, kNx, kNy, z.data(), kNx, kNy, GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("cannot write the synthetic DEM " + path.string());
}

struct SyntheticCase {
  fs::path dir;
  formats::CaseConfig config;
  formats::Georef georef;
  solver::monitors::MonitorTable table;
  double crossed_volume_expected = 0.0;  // m3 beyond the section at the end
};

// The case (files on disk but no run outputs yet).
inline SyntheticCase make_case(const std::string& tag) {
  SyntheticCase c;
  c.dir = fs::temp_directory_path() / ("slidewave_post_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(c.dir);
  fs::create_directories(c.dir / "build");
  write_dem(c.dir / "dem.tif");
  write_dem(c.dir / "failure.tif", 4.0);
  auto& cfg = c.config;
  cfg.case_dir = c.dir;
  cfg.case_file = c.dir / "case.toml";
  cfg.info.name = "synthetic";
  cfg.terrain = formats::TerrainSection{c.dir / "dem.tif", c.dir / "failure.tif", std::nullopt, {385100, 3800300, 385900, 3800900}};
  cfg.output.raster_resolution = 10.0;
  cfg.output.wet_threshold = 0.01;
  cfg.mesh.size = 10.0;
  formats::MaterialSection water, slide;
  water.name = "water";
  slide.name = "slide";
  slide.model = formats::MaterialModel::bingham;
  cfg.materials = {{"water", water}, {"slide", slide}};
  // The section crosses the valley north-south at local x = 0.
  cfg.sections = {formats::SectionLine{"dam", {{kOriginX, 3800400}, {kOriginX, 3800800}}, std::nullopt, ""}};
  cfg.probes = {formats::ProbeSection{"P1", kOriginX - 30, kOriginY, 95.0}, formats::ProbeSection{"G1", kOriginX - 30, kOriginY, std::nullopt}};
  c.georef.crs_wkt = utm11n_wkt();
  c.georef.epsg = 32611;
  c.georef.origin = {kOriginX, kOriginY};
  c.georef.crs_name = "WGS 84 / UTM zone 11N";
  c.georef.dem_grid.geotransform = {kWest, kCell, 0, kNorth, 0, -kCell};
  c.georef.dem_grid.columns = kNx;
  c.georef.dem_grid.rows = kNy;
  c.georef.aoi = cfg.terrain->aoi;
  formats::write_georef(c.georef, c.dir / "build" / "georef.json");
  return c;
}

// Runs the monitors on the moving blocks and writes run/monitors.h5 and run/envelopes.h5,
// and (snapshot_every > 0) a fields snapshot every that many steps in run/snapshots/.
inline void run_synthetic(SyntheticCase& c, int snapshot_every = 0) {
  namespace mon = solver::monitors;
  const auto spec = make_monitor_spec(c.config, {"water", "slide"}, c.georef, 3);
  mon::RunMonitors<3> monitors(spec);
  c.table = mon::MonitorTable({{"time", "s", "simulated time"}});
  c.table.add_columns(monitors.columns());
  // Water: x in [-60, -20], y in [-50, 50], z in [90, 100] (local); slide: x in [-60, -20],
  // y in [60, 100], 4 m thick, thinning to 1 m.
  auto mesh = solver::monitors::testing::box_mesh<3>({-60, -50, 90}, {-20, 50, 100}, {8, 10, 2}, 0);
  solver::monitors::testing::append(mesh, solver::monitors::testing::box_mesh<3>({-60, 60, 90}, {-20, 100, 94}, {4, 4, 2}, 1));
  const int steps = static_cast<int>(kDuration / kDt + 0.5);
  fs::create_directories(c.dir / "run" / "snapshots");
  mesh.material_names = {"water", "slide"};
  for (int s = 0; s <= steps; ++s) {
    const double t = s * kDt;
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
      if (mesh.nodes.material[i] == 0) {
        mesh.nodes.v[i] = {kSpeed, 0, 0};
        mesh.nodes.p[i] = 1000 * 9.81 * (100 - mesh.nodes.x[i][2]);
        if (s > 0) mesh.nodes.x[i][0] += kSpeed * kDt;
      } else if (s == steps) {
        mesh.nodes.x[i][2] = 90 + (mesh.nodes.x[i][2] - 90) * 0.25;  // the slide settles to 1 m
      }
    }
    std::vector<double> row{t};
    const auto values = monitors.sample(mesh, t);
    if (snapshot_every > 0 && s % snapshot_every == 0)
      solver::output::write_snapshot<3>(c.dir / "run" / solver::output::snapshot_name(s), mesh, t, s);
    row.insert(row.end(), values.begin(), values.end());
    c.table.append_row(row);
  }
  fs::create_directories(c.dir / "run");
  c.table.write(c.dir / "run" / "monitors.h5");
  mon::write_envelopes(c.dir / "run" / "envelopes.h5", *monitors.envelopes());
  c.crossed_volume_expected = 10.0 * 100.0 * (-20.0 + kSpeed * kDuration);
}

}  // namespace slidewave::postproc::testing
