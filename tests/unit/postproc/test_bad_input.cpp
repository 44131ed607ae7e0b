// Bad monitor input is refused before the run or post starts, with a message naming the
// place (exit 3): a section outside the domain, a probe below the terrain, a section file in
// another CRS than the DEM's; and a build/ that is not prep's for the case as it is now.
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli/app.hpp"
#include "postproc/post.hpp"
#include "postproc/run_setup.hpp"
#include "synthetic_case.hpp"

namespace slidewave::postproc {
namespace {

using testing::kOriginX;
using testing::kOriginY;

std::string joined(const std::vector<formats::Diagnostic>& problems) {
  std::string s;
  for (const auto& p : problems) s += p.to_string() + "\n";
  return s;
}

struct CliOutcome {
  int status = 0;
  std::string log;  // stderr
};

// `slidewave ARGS...` in this process, its stderr captured.
CliOutcome run_cli(std::vector<std::string> args) {
  args.insert(args.begin(), "slidewave");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  CliOutcome outcome;
  outcome.status = cli::run_command_line(static_cast<int>(argv.size()), argv.data());
  outcome.log = ::testing::internal::GetCapturedStderr();
  return outcome;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The synthetic case as a case file, with its [terrain] `dem` and `aoi` given.
void write_case_file(const testing::SyntheticCase& c, const std::string& dem, const std::string& aoi) {
  std::ofstream(c.dir / "case.toml") << "[case]\nname = \"synthetic\"\n[terrain]\ndem = \"" << dem
                                     << "\"\nfailure_surface = \"failure.tif\"\naoi = " << aoi << R"(
[mesh]
size = 10
[materials.water]
model = "newtonian"
density = 1000
viscosity = 0.001
[parts.water]
material = "water"
[solver]
end_time = 20
[output]
raster_resolution = 10
)";
}

TEST(BadMonitorInput, TheSyntheticCaseIsClean) {
  auto c = testing::make_case("clean");
  EXPECT_EQ(joined(check_monitor_inputs(c.config, c.georef)), "");
  std::filesystem::remove_all(c.dir);
}

TEST(BadMonitorInput, SectionOutsideTheDomainIsNamed) {
  auto c = testing::make_case("outside");
  // The AOI ends at x = 385900: the second point is 500 m beyond it.
  c.config.sections.push_back({"far", {{kOriginX, kOriginY}, {386400, kOriginY}}, std::nullopt, ""});
  const auto problems = check_monitor_inputs(c.config, c.georef);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_EQ(problems[0].key, "sections.far.line[1]");
  EXPECT_NE(problems[0].message.find("outside the domain"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("386400"), std::string::npos) << problems[0].message;
  // Before prep there is no georef.json: the DEM alone gives the domain (validate calls this).
  EXPECT_EQ(joined(check_monitor_inputs(c.config, std::nullopt)), joined(problems));
  std::filesystem::remove_all(c.dir);
}

TEST(BadMonitorInput, ProbeBelowTheTerrainIsNamed) {
  auto c = testing::make_case("below");
  // The DEM is at 90 + 0.1 * 200 = 110 m at 200 m east of the valley axis.
  c.config.probes.push_back({"buried", kOriginX + 200, kOriginY, 105.0});
  c.config.probes.push_back({"above", kOriginX + 200, kOriginY, 115.0});
  c.config.probes.push_back({"offmap", kOriginX + 2000, kOriginY, 115.0});
  const auto problems = check_monitor_inputs(c.config, c.georef);
  ASSERT_EQ(problems.size(), 2u) << joined(problems);
  EXPECT_EQ(problems[0].key, "probes.buried.z");
  EXPECT_NE(problems[0].message.find("below the terrain"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("110.00"), std::string::npos) << problems[0].message;
  EXPECT_EQ(problems[1].key, "probes.offmap");
  std::filesystem::remove_all(c.dir);
}

TEST(BadMonitorInput, SectionFileInAnotherCrsIsRefused) {
  auto c = testing::make_case("crs");
  const auto path = c.dir / "section_wgs84.geojson";
  {
    GDALAllRegister();
    DatasetPtr ds(GetGDALDriverManager()->GetDriverByName("GeoJSON")->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    OGRLayer* layer = ds->CreateLayer("sections", &wgs84, wkbLineString, nullptr);
    OGRFeature f(layer->GetLayerDefn());
    OGRLineString line;
    line.addPoint(-118.25, 34.34);
    line.addPoint(-118.24, 34.35);
    f.SetGeometry(&line);
    ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  }
  c.config.sections.push_back({"wgs", {}, path, ""});
  const auto problems = check_monitor_inputs(c.config, c.georef);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_EQ(problems[0].file, path);
  EXPECT_NE(problems[0].message.find("differs from the DEM's CRS"), std::string::npos) << problems[0].message;
  // The same line in the case's CRS is accepted and read.
  const auto utm_path = c.dir / "section_utm.geojson";
  {
    DatasetPtr ds(GetGDALDriverManager()->GetDriverByName("GeoJSON")->Create(utm_path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference utm;
    utm.importFromEPSG(32611);
    OGRLayer* layer = ds->CreateLayer("sections", &utm, wkbLineString, nullptr);
    OGRFeature f(layer->GetLayerDefn());
    OGRLineString line;
    line.addPoint(kOriginX + 100, 3800400);
    line.addPoint(kOriginX + 100, 3800800);
    f.SetGeometry(&line);
    ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  }
  c.config.sections.back().file = utm_path;
  std::vector<formats::Diagnostic> none;
  const auto resolved = resolve_sections(c.config, c.georef.crs_wkt, none);
  EXPECT_TRUE(none.empty()) << joined(none);
  ASSERT_EQ(resolved.size(), 2u);
  EXPECT_EQ(resolved[1].line.size(), 2u);
  EXPECT_EQ(resolved[1].line[0][0], kOriginX + 100);
  std::filesystem::remove_all(c.dir);
}

// The command line: `slidewave post` on a case with a section outside the domain exits 3
// and writes nothing, though the run outputs are all there.
TEST(BadMonitorInput, PostExitsWithThreeBeforeWritingAnything) {
  auto c = testing::make_case("cli");
  testing::run_synthetic(c);
  write_case_file(c, "dem.tif", "[385100, 3800300, 385900, 3800900]");
  std::ofstream(c.dir / "case.toml", std::ios::app) << R"([[probes]]
name = "P1"
x = 385470
y = 3800600
z = 95
[[sections]]
name = "dam"
line = [[385500, 3800400], [385500, 3800800]]
[[sections]]
name = "far"
line = [[385500, 3800600], [386400, 3800600]]
)";
  const std::string case_file = (c.dir / "case.toml").string();
  const auto post = run_cli({"post", case_file});
  EXPECT_EQ(post.status, 3) << post.log;
  EXPECT_NE(post.log.find("sections.far.line[1]: point (386400.00, 3800600.00) is outside the domain"), std::string::npos)
      << post.log;
  EXPECT_EQ(post.log.find("dam"), std::string::npos) << "the good section is not blamed: " << post.log;
  EXPECT_FALSE(std::filesystem::exists(c.dir / "out" / "sections.nc"));
  EXPECT_FALSE(std::filesystem::exists(c.dir / "out" / "maps"));
  // `slidewave validate` reports it too, and so does the run's set-up (make_monitor_spec).
  const auto validate = run_cli({"validate", case_file});
  EXPECT_EQ(validate.status, 3) << validate.log;
  EXPECT_NE(validate.log.find("sections.far.line[1]"), std::string::npos) << validate.log;
  c.config.sections.push_back({"far", {{kOriginX, kOriginY}, {386400, kOriginY}}, std::nullopt, ""});
  EXPECT_THROW(make_monitor_spec(c.config, {"water", "slide"}, c.georef, 3), formats::InputError);
  std::filesystem::remove_all(c.dir);
}

// A case whose AOI changed since prep: run and post stop with exit 3 naming terrain.aoi and
// build/georef.json, before they write anything (with --overwrite, so that only the check can
// stop them); the run before reading the mesh (an empty build/mesh.msh here).
TEST(BadBuildInput, RunAndPostRefuseABuildPreparedForAnotherAoi) {
  auto c = testing::make_case("other_aoi");
  testing::run_synthetic(c);
  std::ofstream(c.dir / "build" / "mesh.msh") << "";
  write_case_file(c, "dem.tif", "[385100, 3800300, 385800, 3800900]");  // prep's: xmax 385900
  const std::string monitors_before = file_bytes(c.dir / "run" / "monitors.h5");
  for (const char* stage : {"run", "post"}) {
    const auto outcome = run_cli({stage, "--overwrite", (c.dir / "case.toml").string()});
    EXPECT_EQ(outcome.status, 3) << stage << ": " << outcome.log;
    EXPECT_NE(outcome.log.find("case.toml: terrain.aoi: the AOI is [385100.00, 3800300.00, 385800.00, 3800900.00] but"),
              std::string::npos)
        << stage << ": " << outcome.log;
    EXPECT_NE(outcome.log.find("georef.json was prepared for [385100.00, 3800300.00, 385900.00, 3800900.00]"),
              std::string::npos)
        << stage << ": " << outcome.log;
  }
  EXPECT_EQ(file_bytes(c.dir / "run" / "monitors.h5"), monitors_before) << "the run rewrote its monitors";
  EXPECT_FALSE(std::filesystem::exists(c.dir / "run" / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(c.dir / "out"));
  // The same AOI as prep's passes the check.
  EXPECT_TRUE(check_prep_matches_case(c.config, c.georef, c.dir / "build" / "georef.json").empty());
  std::filesystem::remove_all(c.dir);
}

// A DEM that GDAL cannot open, after prep (the file replaced): run and post name terrain.dem
// and stop with exit 3 before writing; post used to write every map, then fail (exit 1) in
// the plots, which draw the hillshade from the DEM.
TEST(BadBuildInput, RunAndPostNameAnUnreadableDemBeforeWritingAnything) {
  auto c = testing::make_case("unreadable_dem");
  testing::run_synthetic(c);
  std::ofstream(c.dir / "build" / "mesh.msh") << "";
  std::ofstream(c.dir / "not_a_raster.tif") << "not a GeoTIFF\n";
  write_case_file(c, "not_a_raster.tif", "[385100, 3800300, 385900, 3800900]");
  for (const char* stage : {"run", "post"}) {
    const auto outcome = run_cli({stage, "--overwrite", (c.dir / "case.toml").string()});
    EXPECT_EQ(outcome.status, 3) << stage << ": " << outcome.log;
    EXPECT_NE(outcome.log.find("not_a_raster.tif: terrain.dem: GDAL cannot open this raster"), std::string::npos)
        << stage << ": " << outcome.log;
  }
  EXPECT_FALSE(std::filesystem::exists(c.dir / "run" / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(c.dir / "out"));
  std::filesystem::remove_all(c.dir);
}

// An AOI off the DEM after prep is said once, as the AOI's fault, not as every section and
// probe outside an empty domain.
TEST(BadBuildInput, AnAoiOffTheDemIsBlamedNotTheMonitors) {
  auto c = testing::make_case("aoi_off_dem");
  c.config.terrain->aoi = {485100, 3800300, 485900, 3800900};
  const auto problems = check_monitor_inputs(c.config, c.georef);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_EQ(problems[0].key, "terrain.aoi");
  EXPECT_NE(problems[0].message.find("does not overlap the DEM [385000.00, 3800200.00, 386000.00, 3801000.00]"),
            std::string::npos)
      << problems[0].message;
  // Before prep, prep's own checks say it (check_prep_inputs): not twice in `validate`.
  EXPECT_TRUE(check_monitor_inputs(c.config, std::nullopt).empty());
  std::filesystem::remove_all(c.dir);
}

}  // namespace
}  // namespace slidewave::postproc

namespace slidewave::postproc {
namespace {

// Lab cases: the domain is the mesh (a 2D flume 0..2 m long, 0..0.5 m high).
TEST(BadMonitorInput, LabSectionOrProbeOutsideTheMeshIsNamed) {
  auto mesh = solver::monitors::testing::box_mesh<2>({0, 0}, {2, 0.5}, {8, 2}, 0);
  formats::CaseConfig config;
  config.case_file = "flume/case.toml";
  solver::monitors::MonitorSpec spec;
  spec.sections = {{"gate", {{1.0, 0.0}, {1.0, 1.0}}, 0.0}, {"beyond", {{2.5, 0.0}, {2.5, 1.0}}, 0.0}};
  spec.probes = {{"inside", {1.0, 0.2, 0.0}, false}, {"high", {1.0, 0.7, 0.0}, false}, {"gauge", {1.5, 9.0, 0.0}, true}};
  const auto problems = check_monitors_in_mesh<2>(config, spec, mesh);
  ASSERT_EQ(problems.size(), 2u) << joined(problems);
  EXPECT_EQ(problems[0].key, "sections.beyond.line[0]");
  EXPECT_NE(problems[0].message.find("outside the mesh"), std::string::npos);
  EXPECT_EQ(problems[1].key, "probes.high");  // a gauge only needs its x inside
}

}  // namespace
}  // namespace slidewave::postproc
