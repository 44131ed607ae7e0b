// prep on real terrain, on a small synthetic valley: the mesh keeps the rasters' volumes,
// names its groups as DESIGN.md, is reproducible byte for byte, and every bad input of
// DESIGN.md is refused with a message naming the file or key (exit code 3).
#include <gmsh.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "formats/errors.hpp"
#include "formats/georef.hpp"
#include "formats/msh_file.hpp"
#include "preproc/prep.hpp"
#include "solver/mesh/mesh_from_msh.hpp"
#include "synthetic_terrain.hpp"

namespace fs = std::filesystem;
using slidewave::formats::Diagnostic;
using slidewave::formats::InputError;
using slidewave::formats::Overwrite;
using namespace slidewave::preproc;
using slidewave::preproc::testing::read_file;
using slidewave::preproc::testing::SyntheticTerrain;

namespace {

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }

// The diagnostics of a spoilt case: at least one, and one of them names `what` and `where`.
void expect_problem(const SyntheticTerrain& t, const std::string& where, const std::string& what) {
  const auto problems = check_prep_inputs(t.config);
  ASSERT_FALSE(problems.empty()) << "expected a problem about " << what;
  std::string all;
  bool found = false;
  for (const auto& p : problems) {
    const std::string text = p.to_string();
    all += text + "\n";
    found |= text.find(where) != std::string::npos && text.find(what) != std::string::npos;
  }
  EXPECT_TRUE(found) << "no diagnostic names \"" << where << "\" and \"" << what << "\":\n" << all;
  // prep refuses before writing anything.
  EXPECT_THROW(run_prep(t.config, Overwrite::allow), InputError);
  EXPECT_FALSE(fs::exists(t.dir / "build" / "mesh.msh"));
}

}  // namespace

TEST(TerrainPrep, MeshVolumesMatchTheRastersAndGroupsAreNamed) {
  SyntheticTerrain t("volumes");
  t.write();
  const PrepOutcome outcome = run_prep(t.config, Overwrite::forbid);
  const auto report = read_json(outcome.report);
  for (const char* part : {"landslide", "water"}) {
    const auto& v = report["volumes"][part];
    EXPECT_GT(v["raster"].get<double>(), 0.0) << part;
    EXPECT_LT(std::abs(v["relative_difference_percent"].get<double>()), 1.0) << part << ": " << v.dump();
  }
  // The slide is an elliptic paraboloid: pi a b h / 2 (rasters at 10 m resolve it to 0.5 %).
  const double paraboloid = M_PI * t.slide_a * t.slide_b * t.slide_depth / 2.0;
  EXPECT_NEAR(report["volumes"]["landslide"]["raster"].get<double>(), paraboloid, 0.005 * paraboloid);
  EXPECT_TRUE(report["rasters"]["lake_reaches_aoi_edge"].get<bool>()) << "the valley leaves the AOI upstream";

  // The file opens in gmsh with the groups of DESIGN.md.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::open(outcome.mesh.string());
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  std::set<std::pair<int, std::string>> names;
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    names.emplace(dim, name);
  }
  double xmin, ymin, zmin, xmax, ymax, zmax;
  gmsh::model::getBoundingBox(-1, -1, xmin, ymin, zmin, xmax, ymax, zmax);
  gmsh::finalize();
  for (const auto& expected : std::set<std::pair<int, std::string>>{
           {3, "water"}, {3, "landslide"}, {2, "terrain"}, {2, "basal"}, {2, "dam"}, {2, "wall"}})
    EXPECT_TRUE(names.count(expected)) << expected.second;

  // The run stage's own MSH reader (formats/msh_file.hpp) reads it: same groups, and its
  // tetrahedra add up to the reported volumes.
  const auto msh = slidewave::formats::read_msh(outcome.mesh);
  for (const char* part : {"landslide", "water"}) {
    double volume = 0.0;
    for (std::size_t e : msh.elements_in_group(3, part)) {
      const auto& a = msh.nodes[msh.tetrahedra.node(e, 0)];
      std::array<std::array<double, 3>, 3> d;
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) d[k][i] = msh.nodes[msh.tetrahedra.node(e, k + 1)][i] - a[i];
      volume += std::abs(d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                         d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0])) / 6.0;
    }
    EXPECT_NEAR(volume, report["volumes"][part]["mesh"].get<double>(), 1e-5 * volume) << part;  // report: 6 digits
  }
  EXPECT_TRUE(msh.has_group(2, "basal"));
  EXPECT_FALSE(msh.elements_in_group(2, "dam").empty());

  // Local coordinates: origin a round point near the AOI centre, georef.json says which.
  const auto georef = slidewave::formats::read_georef(t.dir / "build" / "georef.json");
  EXPECT_EQ(georef.epsg, 32633);
  EXPECT_DOUBLE_EQ(georef.origin[0], t.x0 + 600.0);
  EXPECT_DOUBLE_EQ(georef.origin[1], t.y0 + 500.0);
  EXPECT_NEAR(xmin, -550.0, 1e-6);
  EXPECT_NEAR(xmax, 550.0, 1e-6);
  EXPECT_NEAR(ymin, -450.0, 1e-6);
  EXPECT_NEAR(ymax, 450.0, 1e-6);
  EXPECT_NEAR(zmax, t.dem(t.x0 + 1150.0, t.y0 + 50.0), 2.0) << "highest point: an upstream corner";
}

// DESIGN: deterministic outputs. The report too: the time taken is printed, not written.
TEST(TerrainPrep, SameInputsGiveByteIdenticalOutputs) {
  SyntheticTerrain t("repeat");
  t.write();
  const PrepOutcome outcome = run_prep(t.config, Overwrite::forbid);
  std::map<std::string, std::string> first;
  for (const char* name : {"mesh.msh", "georef.json", "prep_report.json"}) first[name] = read_file(t.dir / "build" / name);
  run_prep(t.config, Overwrite::allow);
  for (const auto& [name, text] : first) EXPECT_EQ(text, read_file(t.dir / "build" / name)) << name;
  EXPECT_GT(first["mesh.msh"].size(), 10000u);
  EXPECT_NE(outcome.summary.find("time "), std::string::npos) << "the time taken is still shown";
}

// The rigid faces (terrain, basal, dam, wall) close the fluid's side of the domain: every
// edge of them is shared by two faces, except on the AOI's border. A hole lets a fluid node
// through without crossing a face, where the wall contact cannot stop it (measured on the
// Vajont demo: a water node at 17.7 m/s went into the dam at its south abutment at 24.7 s,
// through the gap between the lake's shoreline and the crest that the shoreline's cut of the
// plan triangles left beside the uncut dam triangles; the terrain lift put it back).
TEST(TerrainPrep, RigidFacesHaveNoHoleInsideTheAoi) {
  SyntheticTerrain t("closed");
  t.write();
  const PrepOutcome outcome = run_prep(t.config, Overwrite::forbid);
  const auto msh = slidewave::formats::read_msh(outcome.mesh);
  std::map<std::pair<int, int>, int> uses;
  std::size_t faces = 0;
  for (const char* group : {"terrain", "basal", "dam", "wall"})
    for (std::size_t e : msh.elements_in_group(2, group)) {
      ++faces;
      for (int k = 0; k < 3; ++k) {
        const int a = msh.triangles.node(e, k), b = msh.triangles.node(e, (k + 1) % 3);
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    }
  ASSERT_GT(faces, 100u);
  // The AOI is 1100 m x 900 m around the local origin (the first test checks the bounds).
  const auto on_border = [&](int n) {
    const auto& x = msh.nodes[static_cast<std::size_t>(n)];
    return std::abs(std::abs(x[0]) - 550.0) < 1e-6 || std::abs(std::abs(x[1]) - 450.0) < 1e-6;
  };
  std::size_t open = 0, over_shared = 0;
  std::string where;
  for (const auto& [edge, count] : uses) {
    over_shared += count > 2;
    if (count != 1 || (on_border(edge.first) && on_border(edge.second))) continue;
    if (++open <= 4)
      for (int n : {edge.first, edge.second}) {
        const auto& x = msh.nodes[static_cast<std::size_t>(n)];
        where += " (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + ")";
      }
  }
  EXPECT_EQ(open, 0u) << "rigid edges with one face inside the AOI, first ones at" << where;
  EXPECT_EQ(over_shared, 0u);
}

TEST(TerrainPrep, FailureSurfaceOnAnotherGridIsResampled) {
  SyntheticTerrain t("warp");
  t.failure_origin = {t.x0 - 5.0, t.y0 + 5.0};  // half a cell off the DEM's grid
  t.write();
  const PrepOutcome outcome = run_prep(t.config, Overwrite::forbid);
  const auto report = read_json(outcome.report);
  EXPECT_LT(std::abs(report["volumes"]["landslide"]["relative_difference_percent"].get<double>()), 1.0);
}

TEST(TerrainChecks, GeographicCrsIsRefused) {
  SyntheticTerrain t("geographic");
  t.dem_epsg = 4326;
  t.failure_epsg = 4326;
  t.write();
  expect_problem(t, "dem.tif", "geographic");
}

TEST(TerrainChecks, CrsMismatchIsRefused) {
  SyntheticTerrain t("mismatch");
  t.failure_epsg = 32632;
  t.write();
  expect_problem(t, "failure_surface.tif", "differs from the DEM");
}

TEST(TerrainChecks, RasterNotCoveringTheAoiIsRefused) {
  SyntheticTerrain t("coverage");
  t.write();
  t.config.terrain->aoi[2] = t.x0 + 1500.0;
  expect_problem(t, "dem.tif", "does not cover the AOI");
}

TEST(TerrainChecks, EmptyIntersectionIsRefused) {
  SyntheticTerrain t("intersection");
  t.write();
  t.config.terrain->aoi = {t.x0 + 5000.0, t.y0, t.x0 + 6000.0, t.y0 + 1000.0};
  expect_problem(t, "terrain.aoi", "empty intersection");
}

TEST(TerrainChecks, NodataInsideTheAoiIsRefused) {
  SyntheticTerrain t("nodata");
  t.dem_values = [](double x, double y) {
    return std::hypot(x - (SyntheticTerrain::x0 + 400), y - (SyntheticTerrain::y0 + 300)) < 30 ? -9999.0 : SyntheticTerrain::dem(x, y);
  };
  t.write();
  expect_problem(t, "dem.tif", "nodata cells inside the AOI");
}

TEST(TerrainChecks, FailureSurfaceAboveTheDemIsAnEmptySlide) {
  SyntheticTerrain t("emptyslide");
  t.failure = [](double x, double y) { return SyntheticTerrain::dem(x, y) + 5.0; };
  t.write();
  expect_problem(t, "failure_surface.tif", "landslide is empty");
}

TEST(TerrainChecks, SeedAboveTheLevelIsRefused) {
  SyntheticTerrain t("seedhigh");
  t.write();
  t.config.reservoir->seed = {t.x0 + 800.0, t.valley_y + 300.0};  // on the flank, 150 m above the bed
  expect_problem(t, "reservoir.seed", "above the level");
}

TEST(TerrainChecks, SeedOutsideTheDemIsRefused) {
  SyntheticTerrain t("seedout");
  t.write();
  t.config.reservoir->seed = {t.x0 - 500.0, t.valley_y};
  expect_problem(t, "reservoir.seed", "outside the AOI/DEM");
}

TEST(TerrainChecks, LevelOutsideTheDemRangeIsRefused) {
  SyntheticTerrain t("level");
  t.write();
  t.config.reservoir->level = 2000.0;
  expect_problem(t, "reservoir.level", "outside the DEM's elevation range");
}

TEST(TerrainChecks, DamOutsideTheAoiIsRefused) {
  SyntheticTerrain t("damout");
  t.dam_box = {t.x0 + 20.0, t.valley_y - 200.0, t.x0 + 60.0, t.valley_y + 200.0};  // crosses the AOI's west edge
  t.write();
  expect_problem(t, "dam.geojson", "outside the AOI");
}

TEST(TerrainChecks, EveryProblemIsReportedAtOnce) {
  SyntheticTerrain t("several");
  t.write();
  t.config.reservoir->level = 2000.0;
  t.config.dam->footprint = t.dir / "missing.geojson";
  // Both, in one call (a count alone would pass on two messages about either).
  expect_problem(t, "reservoir.level", "");
  expect_problem(t, "missing.geojson: dam.footprint", "file not found");
}

TEST(TerrainChecks, CommandLineExitsWithThree) {
  SyntheticTerrain t("cli");
  t.failure_epsg = 32632;
  t.write();
  std::ofstream(t.dir / "case.toml") << "[case]\nname = \"cli\"\n\n[terrain]\ndem = \"dem.tif\"\n"
                                        "failure_surface = \"failure_surface.tif\"\naoi = [500050, 5000050, 501150, 5000950]\n\n"
                                        "[mesh]\nsize = 40\n\n[materials.rock]\nmodel = \"newtonian\"\ndensity = 2400\nviscosity = 1\n\n"
                                        "[parts.landslide]\nmaterial = \"rock\"\n\n[solver]\nend_time = 1\n";
  const std::string command = std::string("\"") + SLIDEWAVE_EXECUTABLE + "\" prep \"" + (t.dir / "case.toml").string() +
                              "\" > \"" + (t.dir / "out.txt").string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << read_file(t.dir / "out.txt");
  EXPECT_NE(read_file(t.dir / "out.txt").find("failure_surface.tif"), std::string::npos) << read_file(t.dir / "out.txt");
}

TEST(TerrainPrep, SlideThicknessRasterInsteadOfFailureSurface) {
  SyntheticTerrain t("thickness");
  t.failure = [](double x, double y) { return SyntheticTerrain::slide_thickness(x, y); };  // written as thickness
  t.write();
  fs::rename(t.dir / "failure_surface.tif", t.dir / "thickness.tif");
  t.config.terrain->failure_surface.reset();
  t.config.terrain->slide_thickness = t.dir / "thickness.tif";
  const auto report = read_json(run_prep(t.config, Overwrite::forbid).report);
  const double paraboloid = M_PI * t.slide_a * t.slide_b * t.slide_depth / 2.0;
  EXPECT_NEAR(report["volumes"]["landslide"]["raster"].get<double>(), paraboloid, 0.005 * paraboloid);
  EXPECT_LT(std::abs(report["volumes"]["landslide"]["relative_difference_percent"].get<double>()), 1.0);
}

TEST(Georef, JsonRoundTripKeepsEveryField) {
  slidewave::formats::Georef g;
  g.crs_wkt = "PROJCRS[...]";
  g.epsg = 32633;
  g.crs_name = "WGS 84 / UTM zone 33N";
  g.origin = {295500.0, 5126500.0};
  g.dem_grid.geotransform = {293450.0, 10.0, 0.0, 5128010.0, 0.0, -10.0};
  g.dem_grid.columns = 402;
  g.dem_grid.rows = 302;
  g.aoi = {293460.0, 5125000.0, 297460.0, 5128000.0};
  g.dem = "dem.tif";
  const auto j = nlohmann::json::parse(to_json(g).dump());
  EXPECT_EQ(j["dem"]["size"][0], 402);  // DESIGN: the DEM grid as geotransform and size
  const auto back = slidewave::formats::georef_from_json(j, "georef.json");
  EXPECT_EQ(back.crs_wkt, g.crs_wkt);
  EXPECT_EQ(back.epsg, g.epsg);
  EXPECT_EQ(back.origin, g.origin);
  EXPECT_EQ(back.dem_grid.geotransform, g.dem_grid.geotransform);
  EXPECT_EQ(back.dem_grid.columns, 402);
  EXPECT_EQ(back.dem_grid.rows, 302);
  EXPECT_EQ(back.aoi, g.aoi);
  EXPECT_EQ(back.to_crs(1.0, 2.0), (std::array<double, 2>{295501.0, 5126502.0}));
  nlohmann::json broken = j;
  broken.erase("origin");
  EXPECT_THROW(slidewave::formats::georef_from_json(broken, "georef.json"), InputError);
}

TEST(TerrainPrep, SolverBuildsItsPointCloudFromPrepsMesh) {
  SyntheticTerrain t("pointcloud");
  t.write();
  const PrepOutcome outcome = run_prep(t.config, Overwrite::forbid);
  const auto msh = slidewave::formats::read_msh(outcome.mesh);
  const auto cloud = slidewave::solver::particle_mesh_from_msh<3>(
      msh, {{"landslide", 0, {}}, {"water", 1, {}}}, {"rock", "water"});
  std::array<std::size_t, 2> fluid{};
  std::map<slidewave::solver::BoundaryGroup, std::size_t> rigid;
  const auto& nodes = cloud.nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.material[i] >= 0)
      ++fluid[nodes.material[i]];
    else
      ++rigid[nodes.group[i]];
  }
  EXPECT_GT(fluid[0], 100u) << "slide nodes";
  EXPECT_GT(fluid[1], 100u) << "water nodes";
  using slidewave::solver::BoundaryGroup;
  for (auto g : {BoundaryGroup::terrain, BoundaryGroup::basal, BoundaryGroup::dam, BoundaryGroup::wall})
    EXPECT_GT(rigid[g], 0u) << static_cast<int>(g);
}

TEST(TerrainPrep, DrySlideWithoutReservoirOrDam) {
  SyntheticTerrain t("dry");
  t.write();
  t.config.reservoir.reset();
  t.config.dam.reset();
  const auto report = read_json(run_prep(t.config, Overwrite::forbid).report);
  EXPECT_FALSE(report["volumes"].contains("water"));
  EXPECT_LT(std::abs(report["volumes"]["landslide"]["relative_difference_percent"].get<double>()), 1.0);
  const auto msh = slidewave::formats::read_msh(t.dir / "build" / "mesh.msh");
  EXPECT_FALSE(msh.has_group(3, "water"));
  EXPECT_TRUE(msh.has_group(3, "landslide"));
  EXPECT_FALSE(msh.has_group(2, "dam"));
}
