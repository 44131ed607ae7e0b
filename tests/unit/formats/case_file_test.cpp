// The case-file reader on good cases (each value lands in its field, defaults are applied,
// paths resolve against the case file's folder) and on bad ones (every problem at once,
// each with its line and key). The CLI tests (tests/unit/cli) cover the messages end to end.
#include "formats/case_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <functional>

#include <string>
#include <string_view>

#include "formats/errors.hpp"
#include "test_folder.hpp"

namespace slidewave::formats {
namespace {

using testing::TestFolder;

constexpr std::string_view terrain_case = R"(# A full real-terrain case: every section, every key.
[case]
name = "vajont"
description = "1963 rock slide"

[terrain]
dem = "inputs/dem.tif"
failure_surface = "inputs/failure.tif"
aoi = [2310000, 5120000, 2316000, 5124000]

[reservoir]
level = 700.5
seed = [2313000, 5121500]

[dam]
footprint = "inputs/dam.geojson"
crest = 725

[mesh]
size = 20
growth = 1.2
part_size = { landslide = 10, water = 15.5 }

[materials.water]
model = "newtonian"
density = 1000
viscosity = 1e-3

[materials.slide]
model = "frictional_viscoplastic"
density = 2400
viscosity = 1e4
bulk_modulus = 1e8
cohesion = 1500
friction_angle = 32
basal_friction_angle = 12.5
basal_layer = "plane"
regularization = 500

[materials.mud]
model = "bingham"
density = 1800
viscosity = 50
yield_stress = 200

[parts.water]
material = "water"

[parts.landslide]
material = "slide"
initial_velocity = [1.0, -2.0, 0.5]

[solver]
end_time = 120
dt = 0.01
dt_min = 1e-5
cfl = 0.4
alpha = 1.25
velocity_tolerance = 1e-5
pressure_tolerance = 2e-5
max_iterations = 20
max_cutbacks = 4
threads = 2
gravity = [0, 0, -9.80665]
momentum_solver = "cg_jacobi"
pressure_solver = "cg_amg"

[output]
snapshot_interval = 1.0
raster_resolution = 10
wet_threshold = 0.05
checkpoint_interval = 5.0

[[probes]]
name = "Longarone"
x = 2316000
y = 5123000

[[probes]]
name = "deep"
x = 2313000
y = 5121500
z = 650

[[sections]]
name = "dam"
line = [[2312000, 5121000], [2312500, 5121200], [2313000, 5121000]]
min_level = 725

[[sections]]
name = "gorge"
file = "inputs/sections.geojson"
layer = "gorge"
)";

void write_inputs(const TestFolder& folder, const std::string& sub = "inputs") {
  for (const char* name : {"dem.tif", "failure.tif", "dam.geojson", "sections.geojson", "thickness.tif", "flume.geo"})
    folder.write(std::filesystem::path(sub) / name, "only its existence is checked here");
}

TEST(CaseFile, EveryValueLandsInItsField) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("case.toml", terrain_case);
  const CaseConfig c = load_case(file);

  EXPECT_EQ(c.case_file, file);
  EXPECT_EQ(c.case_dir, folder.path());
  EXPECT_EQ(c.info.name, "vajont");
  EXPECT_EQ(c.info.description, "1963 rock slide");

  ASSERT_TRUE(c.terrain);
  EXPECT_EQ(c.terrain->dem, folder.path() / "inputs/dem.tif");
  EXPECT_EQ(c.terrain->failure_surface, folder.path() / "inputs/failure.tif");
  EXPECT_FALSE(c.terrain->slide_thickness);
  EXPECT_EQ(c.terrain->aoi, (std::array<double, 4>{2310000, 5120000, 2316000, 5124000}));
  ASSERT_TRUE(c.reservoir);
  EXPECT_DOUBLE_EQ(c.reservoir->level, 700.5);
  EXPECT_EQ(c.reservoir->seed, (std::array<double, 2>{2313000, 5121500}));
  ASSERT_TRUE(c.dam);
  EXPECT_EQ(c.dam->footprint, folder.path() / "inputs/dam.geojson");
  EXPECT_DOUBLE_EQ(c.dam->crest, 725);
  EXPECT_FALSE(c.geometry);

  EXPECT_DOUBLE_EQ(c.mesh.size, 20);
  EXPECT_DOUBLE_EQ(c.mesh.growth, 1.2);
  EXPECT_EQ(c.mesh.part_size, (std::map<std::string, double>{{"landslide", 10}, {"water", 15.5}}));

  ASSERT_EQ(c.materials.size(), 3u);
  const MaterialSection& slide = c.materials.at("slide");
  EXPECT_EQ(slide.name, "slide");
  EXPECT_EQ(slide.model, MaterialModel::frictional_viscoplastic);
  EXPECT_DOUBLE_EQ(slide.density, 2400);
  EXPECT_DOUBLE_EQ(slide.viscosity, 1e4);
  EXPECT_DOUBLE_EQ(slide.bulk_modulus, 1e8);
  EXPECT_DOUBLE_EQ(slide.cohesion, 1500);
  EXPECT_DOUBLE_EQ(slide.friction_angle, 32);
  EXPECT_EQ(slide.basal_friction_angle, 12.5);
  EXPECT_EQ(slide.basal_layer, "plane");
  EXPECT_EQ(c.materials.at("mud").basal_layer, "element");  // the default
  EXPECT_DOUBLE_EQ(slide.regularization, 500);
  EXPECT_EQ(c.materials.at("mud").model, MaterialModel::bingham);
  EXPECT_DOUBLE_EQ(c.materials.at("mud").yield_stress, 200);
  EXPECT_EQ(c.materials.at("water").model, MaterialModel::newtonian);

  ASSERT_EQ(c.parts.size(), 2u);  // in key order
  EXPECT_EQ(c.parts[0].group, "landslide");
  EXPECT_EQ(c.parts[0].material, "slide");
  EXPECT_EQ(c.parts[0].initial_velocity, (std::array<double, 3>{1.0, -2.0, 0.5}));
  EXPECT_EQ(c.parts[1].group, "water");
  EXPECT_EQ(c.parts[1].initial_velocity, (std::array<double, 3>{0, 0, 0}));

  EXPECT_DOUBLE_EQ(c.solver.end_time, 120);
  EXPECT_DOUBLE_EQ(c.solver.dt, 0.01);
  EXPECT_DOUBLE_EQ(c.solver.dt_min, 1e-5);
  EXPECT_DOUBLE_EQ(c.solver.cfl, 0.4);
  EXPECT_DOUBLE_EQ(c.solver.alpha, 1.25);
  EXPECT_DOUBLE_EQ(c.solver.velocity_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(c.solver.pressure_tolerance, 2e-5);
  EXPECT_EQ(c.solver.max_iterations, 20);
  EXPECT_EQ(c.solver.max_cutbacks, 4);
  EXPECT_EQ(c.solver.threads, 2);
  EXPECT_EQ(c.solver.gravity, (std::array<double, 3>{0, 0, -9.80665}));
  EXPECT_EQ(c.solver.momentum_solver, "cg_jacobi");
  EXPECT_EQ(c.solver.pressure_solver, "cg_amg");

  EXPECT_DOUBLE_EQ(c.output.snapshot_interval, 1.0);
  EXPECT_DOUBLE_EQ(c.output.raster_resolution, 10);
  EXPECT_DOUBLE_EQ(c.output.wet_threshold, 0.05);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 5.0);

  ASSERT_EQ(c.probes.size(), 2u);
  EXPECT_EQ(c.probes[0].name, "Longarone");
  EXPECT_DOUBLE_EQ(c.probes[0].x, 2316000);
  EXPECT_FALSE(c.probes[0].z);
  EXPECT_EQ(c.probes[1].z, 650);

  ASSERT_EQ(c.sections.size(), 2u);
  EXPECT_EQ(c.sections[0].name, "dam");
  EXPECT_EQ(c.sections[0].line.size(), 3u);
  EXPECT_EQ(c.sections[0].line[1], (std::array<double, 2>{2312500, 5121200}));
  EXPECT_FALSE(c.sections[0].file);
  EXPECT_EQ(c.sections[0].min_level, 725);
  EXPECT_FALSE(c.sections[1].min_level);
  EXPECT_EQ(c.sections[1].file, folder.path() / "inputs/sections.geojson");
  EXPECT_EQ(c.sections[1].layer, "gorge");
  EXPECT_TRUE(c.sections[1].line.empty());
}

TEST(CaseFile, AMinimalLabCaseGetsTheDocumentedDefaults) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("lab/case.toml", R"(
[case]
name = "dam break"
[geometry]
geo = "../inputs/flume.geo"
[materials.water]
model = "newtonian"
density = 1000
viscosity = 0.001
[parts.water]
material = "water"
[solver]
end_time = 1
)");
  const CaseConfig c = load_case(file);
  ASSERT_TRUE(c.geometry);
  EXPECT_EQ(c.geometry->geo, folder.path() / "inputs/flume.geo");
  EXPECT_EQ(c.geometry->dimension, 2);
  EXPECT_FALSE(c.terrain);
  EXPECT_FALSE(c.reservoir);
  EXPECT_DOUBLE_EQ(c.mesh.size, 0.0) << "0: the .geo's own sizes";
  EXPECT_DOUBLE_EQ(c.mesh.growth, 1.3);
  const MaterialSection& water = c.materials.at("water");
  EXPECT_DOUBLE_EQ(water.bulk_modulus, 2.1e9);
  EXPECT_DOUBLE_EQ(water.regularization, 1000);
  EXPECT_FALSE(water.basal_friction_angle);
  EXPECT_DOUBLE_EQ(c.solver.end_time, 1.0);
  EXPECT_DOUBLE_EQ(c.solver.dt, 1e-3);
  EXPECT_DOUBLE_EQ(c.solver.dt_min, 1e-6);
  EXPECT_EQ(c.solver.max_iterations, 10);
  EXPECT_EQ(c.solver.max_cutbacks, 12);
  EXPECT_EQ(c.solver.threads, 0);
  EXPECT_EQ(c.solver.gravity, (std::array<double, 3>{0, -9.81, 0})) << "2D: gravity along -y";
  EXPECT_EQ(c.solver.momentum_solver, "cholmod");
  EXPECT_EQ(c.solver.pressure_solver, "cholmod");
  EXPECT_DOUBLE_EQ(c.output.snapshot_interval, 0.1);
  EXPECT_DOUBLE_EQ(c.output.raster_resolution, 0.0);
  EXPECT_DOUBLE_EQ(c.output.wet_threshold, 0.01);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 0.0) << "no periodic checkpoint unless asked";
  EXPECT_TRUE(c.probes.empty());
  EXPECT_TRUE(c.sections.empty());
  EXPECT_TRUE(c.info.description.empty());
}

TEST(CaseFile, ThreeDimensionalLabCasesTakeThreeComponentsGravityAlongMinusZAndJacobiCgOnK) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("case.toml", R"(
[case]
name = "3d"
[geometry]
geo = "inputs/flume.geo"
dimension = 3
[materials.water]
model = "newtonian"
density = 1000
viscosity = 0.001
[parts.water]
material = "water"
initial_velocity = [0, 0, -1]
[solver]
end_time = 1
)");
  const CaseConfig c = load_case(file);
  EXPECT_EQ(c.geometry->dimension, 3);
  EXPECT_EQ(c.solver.gravity, (std::array<double, 3>{0, 0, -9.81}));
  EXPECT_EQ(c.parts[0].initial_velocity, (std::array<double, 3>{0, 0, -1}));
  EXPECT_EQ(c.solver.momentum_solver, "cg_jacobi") << "3D: K by Jacobi-CG (its factor grows faster than the nodes)";
  EXPECT_EQ(c.solver.pressure_solver, "auto") << "3D: H by CHOLMOD on small meshes, AMG-CG on large ones";
}

TEST(CaseFile, AbsolutePathsAndASlideThicknessAreAccepted) {
  TestFolder folder;
  write_inputs(folder, "elsewhere/inputs");
  write_inputs(folder, "shared");
  std::string text(terrain_case);
  const std::string relative = "failure_surface = \"inputs/failure.tif\"";
  const auto thickness = folder.path() / "shared/thickness.tif";
  text.replace(text.find(relative), relative.size(), "slide_thickness = \"" + thickness.string() + "\"");
  const CaseConfig c = load_case(folder.write("elsewhere/case.toml", text));
  EXPECT_EQ(c.terrain->slide_thickness, thickness);
  EXPECT_FALSE(c.terrain->failure_surface);
  EXPECT_EQ(c.terrain->dem, folder.path() / "elsewhere/inputs/dem.tif");
}

TEST(CaseFile, WindowsLineEndingsAndAByteOrderMarkAreAccepted) {
  // Case files written with Notepad on the analyst's Windows machine.
  TestFolder folder;
  write_inputs(folder);
  std::string text;
  for (char c : std::string_view("[case]\nname = \"crlf\"\n[geometry]\ngeo = \"inputs/flume.geo\"\n"
                                 "[materials.water]\nmodel = \"newtonian\"\ndensity = 1000\nviscosity = 0.001\n"
                                 "[parts.water]\nmaterial = \"water\"\n[solver]\nend_time = 1\n"))
    text += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const CaseConfig c = load_case(folder.write("case.toml", "\xEF\xBB\xBF" + text));
  EXPECT_EQ(c.info.name, "crlf");
  EXPECT_DOUBLE_EQ(c.solver.end_time, 1.0);
}

std::vector<Diagnostic> problems_of(const std::filesystem::path& file) {
  try {
    load_case(file);
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "no InputError for " << file;
  return {};
}

// A water flume lab case (inputs/flume.geo) with extra lines at the end of [geometry] and of
// [solver]: the case the single-key tests below get wrong in one place. [solver] starts at
// line 11 without geometry extras.
std::string flume_case(std::string_view name, std::string_view geometry_extra, std::string_view solver_extra) {
  std::string text = "[case]\nname = \"" + std::string(name) + "\"\n[geometry]\ngeo = \"inputs/flume.geo\"\n";
  text += geometry_extra;
  text += "[materials.water]\nmodel = \"newtonian\"\ndensity = 1000\nviscosity = 0\n";
  text += "[parts.water]\nmaterial = \"water\"\n[solver]\nend_time = 2\n";
  text += solver_extra;
  return text;
}

TEST(CaseFile, EveryProblemIsReportedAtOnceInLineOrder) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("case.toml", R"([case]
name = "many"
[geometry]
geo = "inputs/missing.geo"
[materials.water]
model = "newtonian"
density = 0
viscosity = -1
[parts.water]
material = "water"
initial_velocity = [1, 2, 3, 4]
[solver]
end_time = 1
colour = "blue"
)");
  const auto problems = problems_of(file);
  ASSERT_EQ(problems.size(), 5u);
  const std::vector<std::pair<int, std::string>> expected{
      {4, "geometry.geo"}, {7, "materials.water.density"}, {8, "materials.water.viscosity"},
      {11, "parts.water.initial_velocity"}, {14, "solver.colour"}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(problems[i].line, expected[i].first) << problems[i].to_string();
    EXPECT_EQ(problems[i].key, expected[i].second) << problems[i].to_string();
    EXPECT_EQ(problems[i].file, file);
  }
}

TEST(CaseFile, IntegersAreNumbersButFloatsAreNotIntegers) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("case.toml", flume_case("types", "dimension = 2.0\n", ""));
  const auto problems = problems_of(file);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "geometry.dimension");
  EXPECT_EQ(problems[0].message, "must be an integer (got a float)");
}

TEST(CaseFile, AnUnknownLinearSolverIsNamedWithTheKnownOnes) {
  TestFolder folder;
  write_inputs(folder);
  const auto file = folder.write("case.toml", flume_case("solvers", "", "momentum_solver = \"cg_jacobbi\"\npressure_solver = 3\n"));
  const auto problems = problems_of(file);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].line, 13);
  EXPECT_EQ(problems[0].key, "solver.momentum_solver");
  EXPECT_EQ(problems[0].message,
            "unknown linear solver \"cg_jacobbi\" (did you mean \"cg_jacobi\"?); known: cholmod, cg_jacobi, cg_ic, cg_amg, auto");
  EXPECT_EQ(problems[1].key, "solver.pressure_solver");
  EXPECT_EQ(problems[1].message, "must be a string (got an integer)");
}

// A [solver] key that takes one of a few words: its default, another word it accepts, and
// the message that names the key and the words when a case file has a typo.
void expect_solver_choice(const std::string& key, const std::string& default_word, const std::string& other_word,
                          const std::string& typo, const std::string& message,
                          const std::function<std::string(const CaseConfig&)>& read) {
  TestFolder folder;
  write_inputs(folder);
  EXPECT_EQ(read(load_case(folder.write("default.toml", flume_case("default", "", "")))), default_word);
  const auto other = folder.write("other.toml", flume_case("other", "", key + " = \"" + other_word + "\"\n"));
  EXPECT_EQ(read(load_case(other)), other_word);
  const auto problems = problems_of(folder.write("case.toml", flume_case("typo", "", key + " = \"" + typo + "\"\n")));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "solver." + key);
  EXPECT_EQ(problems[0].message, message);
}

TEST(CaseFile, TheVolumeReferenceIsPreviousOrInitial) {
  expect_solver_choice("volume_reference", "previous", "initial", "start",
                       "unknown volume reference \"start\"; known: previous, initial",
                       [](const CaseConfig& c) { return c.solver.volume_reference; });
}

TEST(CaseFile, TheRemeshMomentumIsLocalSlidesOrOff) {
  expect_solver_choice("remesh_momentum", "off", "local", "on", "unknown remesh momentum \"on\"; known: local, slides, off",
                       [](const CaseConfig& c) { return c.solver.remesh_momentum; });
  // "slides" (session 6's key) loads too: now the local remap of the frictional materials.
  TestFolder folder;
  write_inputs(folder);
  EXPECT_EQ(load_case(folder.write("slides.toml", flume_case("slides", "", "remesh_momentum = \"slides\"\n"))).solver.remesh_momentum,
            "slides");
}

// wall_touch_distance (the remesher's new wall cells, off by default): a number >= 0.
TEST(CaseFile, TheWallTouchDistanceIsANonNegativeNumber) {
  TestFolder folder;
  write_inputs(folder);
  EXPECT_EQ(load_case(folder.write("default.toml", flume_case("default", "", ""))).solver.wall_touch_distance, 0.0);
  EXPECT_EQ(load_case(folder.write("on.toml", flume_case("on", "", "wall_touch_distance = 0.6\n"))).solver.wall_touch_distance, 0.6);
  const auto problems = problems_of(folder.write("bad.toml", flume_case("bad", "", "wall_touch_distance = -0.6\n")));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "solver.wall_touch_distance");
}

// pore_fluid names the fluid in a frictional slide's pores: another material of the case, a
// Newtonian one. Anything else is a problem at the key (exit 3 before any work).
TEST(CaseFile, APoreFluidIsAnotherNewtonianMaterialOfTheCase) {
  TestFolder folder;
  write_inputs(folder);
  auto with = [](const std::string& gravel_line, const std::string& water_line = "") {
    return "[materials.gravel]\nmodel = \"frictional_viscoplastic\"\ndensity = 1620\nviscosity = 0\n"
           "friction_angle = 43\n" + gravel_line +
           "[materials.mud]\nmodel = \"bingham\"\ndensity = 1800\nviscosity = 1\nyield_stress = 200\n"
           "[materials.sea]\nmodel = \"newtonian\"\ndensity = 1025\nviscosity = 0\n" + water_line;
  };
  const auto good = load_case(folder.write("good.toml", flume_case("good", with("pore_fluid = \"water\"\n"), "")));
  EXPECT_EQ(good.materials.at("gravel").pore_fluid, "water");
  EXPECT_FALSE(good.materials.at("water").pore_fluid);
  EXPECT_FALSE(load_case(folder.write("none.toml", flume_case("none", with(""), ""))).materials.at("gravel").pore_fluid);
  const std::vector<std::array<std::string, 4>> bad{
      {"pore_fluid = \"watr\"\n", "", "materials.gravel.pore_fluid", "unknown material \"watr\"; did you mean \"water\"?"},
      {"pore_fluid = \"gravel\"\n", "", "materials.gravel.pore_fluid",
       "must name another material (the fluid in this material's pores), not this one"},
      {"pore_fluid = \"mud\"\n", "", "materials.gravel.pore_fluid", "must name a newtonian material (\"mud\" is \"bingham\")"},
      {"pore_fluid = 1\n", "", "materials.gravel.pore_fluid", "must be a string (got an integer)"},
      {"", "pore_fluid = \"water\"\n", "materials.sea.pore_fluid",
       "applies to model = \"frictional_viscoplastic\" only (this material is \"newtonian\")"}};
  for (const auto& [gravel_line, sea_line, key, message] : bad) {
    const auto problems = problems_of(folder.write("bad.toml", flume_case("bad", with(gravel_line, sea_line), "")));
    ASSERT_EQ(problems.size(), 1u) << gravel_line << sea_line;
    EXPECT_EQ(problems[0].key, key);
    EXPECT_EQ(problems[0].message, message);
  }
}

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("density", "density"), 0u);
  EXPECT_EQ(edit_distance("densty", "density"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
}

TEST(ClosestMatch, SuggestsOnlyPlausibleTypos) {
  const std::vector<std::string> keys{"density", "viscosity", "bulk_modulus", "friction_angle", "basal_friction_angle"};
  EXPECT_EQ(closest_match("densty", keys), "density");
  EXPECT_EQ(closest_match("Density", keys), "density");
  EXPECT_EQ(closest_match("frictionangle", keys), "friction_angle");
  EXPECT_EQ(closest_match("basal_friction", keys), "") << "6 letters short is not a typo";
  EXPECT_EQ(closest_match("colour", keys), "");
  EXPECT_EQ(closest_match("x", {"y"}), "");
}

}  // namespace
}  // namespace slidewave::formats
