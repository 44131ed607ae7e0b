// A build/ that no longer matches the case (build/manifest.json, formats/prep_manifest.hpp):
// after prep, an edited prep key (the reservoir level) or input file (the DEM) makes run and
// post stop with exit 3 before any work, naming the key or the file and saying to run prep
// again; an edited solver key does not.
#include <gtest/gtest.h>

#include <fstream>

#include "formats/case_file.hpp"
#include "formats/prep_manifest.hpp"
#include "synthetic_terrain.hpp"

namespace fs = std::filesystem;
using slidewave::preproc::testing::read_file;
using slidewave::preproc::testing::SyntheticTerrain;

namespace {

// The synthetic valley as a case file, with its level and solver end time given.
void write_case(const SyntheticTerrain& t, const std::string& level, const std::string& end_time) {
  std::ofstream(t.dir / "case.toml") << "[case]\nname = \"manifest\"\n\n[terrain]\ndem = \"dem.tif\"\n"
                                        "failure_surface = \"failure_surface.tif\"\naoi = [500050, 5000050, 501150, 5000950]\n\n"
                                        "[reservoir]\nlevel = " << level << "\nseed = [500800, 5000500]\n\n"
                                        "[dam]\nfootprint = \"dam.geojson\"\ncrest = 160\n\n"
                                        "[mesh]\nsize = 40\n\n[mesh.part_size]\nlandslide = 20\nwater = 20\nterrain = 60\n\n"
                                        "[materials.water]\nmodel = \"newtonian\"\ndensity = 1000\nviscosity = 0.001\n\n"
                                        "[materials.rock]\nmodel = \"newtonian\"\ndensity = 2400\nviscosity = 1\n\n"
                                        "[parts.water]\nmaterial = \"water\"\n\n[parts.landslide]\nmaterial = \"rock\"\n\n"
                                        "[solver]\nend_time = " << end_time << "\ndt = 0.05\n";
}

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

// `slidewave STAGE --overwrite case.toml`, its exit status and output.
Outcome run_stage(const SyntheticTerrain& t, const std::string& stage) {
  const fs::path log = t.dir / (stage + ".txt");
  const std::string command = std::string("\"") + SLIDEWAVE_EXECUTABLE + "\" " + stage + " --overwrite --progress=never \"" +
                              (t.dir / "case.toml").string() + "\" > \"" + log.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(log)};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(PrepManifest, RunAndPostRefuseAnEditedLevelOrInputButNotASolverKey) {
  SyntheticTerrain t("manifest");
  t.write();
  write_case(t, "150", "1");
  const auto prep = run_stage(t, "prep");
  ASSERT_EQ(prep.status, 0) << prep.output;
  ASSERT_TRUE(fs::exists(t.dir / "build" / "manifest.json"));
  const std::string manifest = read_file(t.dir / "build" / "manifest.json");

  // The level edited since prep: run and post name the key, both values and the way out.
  write_case(t, "151", "1");
  for (const std::string stage : {"run", "post"}) {
    const auto outcome = run_stage(t, stage);
    EXPECT_EQ(outcome.status, 3) << stage << ": " << outcome.output;
    EXPECT_TRUE(contains(outcome.output, "case.toml: reservoir.level: is 151.0 but build/ was prepared with 150.0"))
        << stage << ": " << outcome.output;
    EXPECT_TRUE(contains(outcome.output, "run `slidewave prep case.toml` again")) << stage << ": " << outcome.output;
  }
  EXPECT_FALSE(fs::exists(t.dir / "run")) << "the run started on a stale build/";

  // The DEM edited since prep (the level back as prep had it): named by file and key.
  write_case(t, "150", "1");
  fs::copy_file(t.dir / "dem.tif", t.dir / "dem_as_prepared.tif");
  SyntheticTerrain::write_raster(t.dir / "dem.tif", [](double x, double y) { return SyntheticTerrain::dem(x, y) + 0.5; },
                                 {SyntheticTerrain::x0, SyntheticTerrain::y0}, t.dem_epsg);
  const auto edited_dem = run_stage(t, "run");
  EXPECT_EQ(edited_dem.status, 3) << edited_dem.output;
  EXPECT_TRUE(contains(edited_dem.output, "dem.tif: terrain.dem: changed since prep read it")) << edited_dem.output;
  EXPECT_FALSE(fs::exists(t.dir / "run")) << "the run started on a stale build/";

  // The DEM as prep read it and another solver end time: build/ still matches the case.
  fs::copy_file(t.dir / "dem_as_prepared.tif", t.dir / "dem.tif", fs::copy_options::overwrite_existing);
  write_case(t, "150", "0.05");
  const auto config = slidewave::formats::load_case(t.dir / "case.toml");
  EXPECT_TRUE(slidewave::formats::check_prep_manifest(config).empty());
  const auto solver_edit = run_stage(t, "run");
  EXPECT_EQ(solver_edit.status, 0) << solver_edit.output;
  EXPECT_TRUE(fs::exists(t.dir / "run" / "monitors.h5"));
  // Deterministic: prep again on the same case writes the same manifest, byte for byte.
  ASSERT_EQ(run_stage(t, "prep").status, 0);
  EXPECT_EQ(read_file(t.dir / "build" / "manifest.json"), manifest);
  fs::remove_all(t.dir);
}
