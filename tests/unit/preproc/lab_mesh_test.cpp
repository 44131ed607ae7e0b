// prep of lab cases: a .geo with named groups becomes an MSH 4.1 file whose parts have the
// geometry's exact area/volume (straight-sided shapes are meshed without geometric error).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <unistd.h>

#include "formats/errors.hpp"
#include "formats/atomic_file.hpp"
#include "preproc/lab_mesh.hpp"
#include "preproc/prep.hpp"

namespace fs = std::filesystem;
using slidewave::formats::InputError;
using namespace slidewave::preproc;

namespace {

const fs::path data_dir = PREPROC_TEST_DATA;

fs::path fresh_dir(const std::string& name) {
  // One folder per process: other worktrees' test runs share /tmp.
  const fs::path dir =
      fs::temp_directory_path() / ("slidewave_preproc_test_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(LabMesh, TwoDimensionalColumnKeepsItsAreaAndGroups) {
  const fs::path out = fresh_dir("2d") / "mesh.msh";
  const MeshStatistics stats = mesh_geo_file(data_dir / "column_2d.geo", 2, out);
  const GroupStatistics* water = stats.find("water");
  ASSERT_NE(water, nullptr);
  EXPECT_EQ(water->dimension, 2);
  EXPECT_NEAR(water->measure, 0.5, 1e-12);  // 0.5 m x 1 m
  EXPECT_GT(water->elements, 50u);          // h = 0.1 m
  EXPECT_GT(water->min_quality, 0.5);       // gmsh's 2D Delaunay gives well-shaped triangles
  ASSERT_NE(stats.find("wall"), nullptr);
  EXPECT_NEAR(stats.find("wall")->measure, 1.0 + 0.5 + 1.5, 1e-12);  // left wall and right wall
  ASSERT_NE(stats.find("slip"), nullptr);

  const std::string msh = read_file(out);
  EXPECT_EQ(msh.rfind("$MeshFormat\n4.1 0 8", 0), 0u) << "MSH 4.1 ASCII";
  EXPECT_NE(msh.find("\"water\""), std::string::npos);
  EXPECT_NE(msh.find("\"wall\""), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator{}), 1)
      << "only mesh.msh: the temporary file is renamed";
}

TEST(LabMesh, ThreeDimensionalColumnKeepsItsVolume) {
  const fs::path out = fresh_dir("3d") / "mesh.msh";
  const MeshStatistics stats = mesh_geo_file(data_dir / "column_3d.geo", 3, out);
  const GroupStatistics* water = stats.find("water");
  ASSERT_NE(water, nullptr);
  EXPECT_EQ(water->dimension, 3);
  EXPECT_NEAR(water->measure, 0.4 * 0.3 * 0.6, 1e-12);
  EXPECT_GT(water->elements, 100u);
  EXPECT_GT(water->min_quality, 0.05);
  EXPECT_NEAR(stats.find("slip")->measure, 0.4 * 0.3, 1e-12);
}

TEST(LabMesh, CaseMeshSizeReplacesTheGeoSizes) {
  // column_2d.geo gives h = 0.1 m; mesh.size = 0.05 m halves it: about 4x the triangles.
  const fs::path dir = fresh_dir("size");
  const auto own = mesh_geo_file(data_dir / "column_2d.geo", 2, dir / "own.msh");
  const auto finer = mesh_geo_file(data_dir / "column_2d.geo", 2, dir / "finer.msh", slidewave::formats::Overwrite::allow, 0.05);
  const double ratio = static_cast<double>(finer.find("water")->elements) / own.find("water")->elements;
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.5);
  EXPECT_NEAR(finer.find("water")->measure, 0.5, 1e-12);
}

TEST(LabMesh, SameGeoGivesByteIdenticalMesh) {
  const fs::path dir = fresh_dir("repeat");
  mesh_geo_file(data_dir / "column_3d.geo", 3, dir / "a.msh");
  mesh_geo_file(data_dir / "column_3d.geo", 3, dir / "b.msh");
  EXPECT_EQ(read_file(dir / "a.msh"), read_file(dir / "b.msh"));
}

TEST(LabMesh, GeoWithoutVolumeGroupIsAnInputErrorNamingTheFile) {
  const fs::path out = fresh_dir("novolume") / "mesh.msh";
  try {
    mesh_geo_file(data_dir / "no_volume_group.geo", 3, out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no_volume_group.geo"), std::string::npos) << message;
    EXPECT_NE(message.find("no physical volume group"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(LabMesh, UnreadableGeoIsAnInputError) {
  const fs::path out = fresh_dir("syntax") / "mesh.msh";
  EXPECT_THROW(mesh_geo_file(data_dir / "syntax_error.geo", 2, out), InputError);
  EXPECT_THROW(mesh_geo_file(data_dir / "missing.geo", 2, out), InputError);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Prep, LabCaseWritesMeshAndReport) {
  const fs::path dir = fresh_dir("prepcase");
  slidewave::formats::CaseConfig config;
  config.case_file = dir / "case.toml";
  config.case_dir = dir;
  config.info.name = "column";
  config.geometry = slidewave::formats::GeometrySection{data_dir / "column_2d.geo", 2};
  const PrepOutcome outcome = run_prep(config, slidewave::formats::Overwrite::forbid);
  EXPECT_THROW(run_prep(config, slidewave::formats::Overwrite::forbid), InputError) << "outputs exist";
  EXPECT_NO_THROW(run_prep(config, slidewave::formats::Overwrite::allow));
  EXPECT_EQ(outcome.mesh, dir / "build" / "mesh.msh");
  EXPECT_TRUE(fs::exists(outcome.mesh));
  const std::string report = read_file(outcome.report);
  EXPECT_NE(report.find("\"water\""), std::string::npos);
  EXPECT_NE(outcome.summary.find("water"), std::string::npos);
}
