// run/monitors.h5 and run/envelopes.h5: what is written reads back, files are byte-identical
// for identical inputs (no timestamps), and no temporary file stays behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "solver/monitors/envelope_file.hpp"
#include "solver/monitors/run_monitors.hpp"
#include "synthetic_mesh.hpp"

namespace slidewave::solver::monitors {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("slidewave_test_monitors_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

MonitorSpec spec_3d() {
  MonitorSpec spec;
  spec.roles = {MaterialRole::water, MaterialRole::slide};
  OutputGrid g;
  g.west = -2; g.north = 12; g.cell_size = 1; g.nx = 14; g.ny = 14;
  g.bed.assign(g.cell_count(), -1.0);
  spec.grid = g;
  spec.probes = {{"P1", {5, 5, 1}, false}, {"G1", {5, 5, 0}, true}};
  spec.sections = {{"S1", {{5.5, -1}, {5.5, 11}}, 0.0}};
  return spec;
}

void run_block(RunMonitors<3>& monitors, MonitorTable& table) {
  auto mesh = testing::box_mesh<3>({0, 0, 0}, {5, 10, 2}, {5, 10, 2}, 0);
  auto field = [](const Vec<3>&) { return Vec<3>{0.5, 0, 0}; };
  testing::set_velocity<3>(mesh, field);
  for (int s = 0; s <= 10; ++s) {
    if (s > 0) testing::advance<3>(mesh, field, 0.2);
    std::vector<double> row{0.2 * s};
    const auto values = monitors.sample(mesh, 0.2 * s);
    row.insert(row.end(), values.begin(), values.end());
    table.append_row(row);
  }
}

TEST(MonitorFiles, TableAndEnvelopesReadBackAndAreDeterministic) {
  std::string first_table, first_maps;
  for (int pass = 0; pass < 2; ++pass) {
    RunMonitors<3> monitors(spec_3d());
    MonitorTable table({{"time", "s", "simulated time"}});
    table.add_columns(monitors.columns());
    run_block(monitors, table);
    const fs::path table_path = scratch("monitors.h5"), maps_path = scratch("envelopes.h5");
    table.write(table_path);
    write_envelopes(maps_path, *monitors.envelopes());
    EXPECT_FALSE(fs::exists(table_path.string() + ".part"));
    if (pass == 0) {
      first_table = bytes_of(table_path);
      first_maps = bytes_of(maps_path);
      const MonitorTable back = MonitorTable::read(table_path);
      ASSERT_EQ(back.columns().size(), table.columns().size());
      for (std::size_t c = 0; c < table.columns().size(); ++c) {
        EXPECT_EQ(back.columns()[c].name, table.columns()[c].name);  // creation order kept
        EXPECT_EQ(back.columns()[c].units, table.columns()[c].units);
      }
      // The block (2 m deep, 10 m wide) crosses x = 5.5 at 0.5 m/s from t = 1 s on.
      const auto& q = back.values("section.S1.water_discharge");
      EXPECT_NEAR(q.back(), 0.5 * 2 * 10, 1e-9);
      EXPECT_EQ(q.front(), 0.0);
      EXPECT_NEAR(back.values("gauge.G1.depth").front(), 2.0, 1e-12);
      EXPECT_NEAR(back.values("probe.P1.vx").back(), 0.5, 1e-12);
      const EnvelopeMaps maps = read_envelopes(maps_path);
      EXPECT_EQ(maps.grid.nx, 14);
      EXPECT_EQ(maps.grid.bed[3], -1.0);
      const auto& original = monitors.envelopes()->eta_max;
      ASSERT_EQ(maps.eta_max.size(), original.size());
      for (std::size_t c = 0; c < original.size(); ++c)
        EXPECT_TRUE(maps.eta_max[c] == original[c] || (std::isnan(maps.eta_max[c]) && std::isnan(original[c])));
    } else {
      EXPECT_EQ(bytes_of(table_path), first_table) << "monitors.h5 differs between identical runs";
      EXPECT_EQ(bytes_of(maps_path), first_maps) << "envelopes.h5 differs between identical runs";
    }
  }
  fs::remove_all(scratch("").parent_path());
}

TEST(MonitorFiles, TwoDimensionalRunsHaveNoMaps) {
  MonitorSpec spec = spec_3d();
  EXPECT_THROW(RunMonitors<2>{spec}, std::invalid_argument);
  spec.grid.reset();
  RunMonitors<2> monitors(spec);
  EXPECT_EQ(monitors.envelopes(), nullptr);
  // 2D: discharge per unit width.
  const auto& columns = monitors.columns();
  const auto q = std::find_if(columns.begin(), columns.end(),
                              [](const Column& c) { return c.name == "section.S1.water_discharge"; });
  ASSERT_NE(q, columns.end());
  EXPECT_EQ(q->units, "m2 s-1");
  EXPECT_EQ(std::count_if(columns.begin(), columns.end(), [](const Column& c) { return c.name == "probe.P1.vz"; }), 0);
}

}  // namespace
}  // namespace slidewave::solver::monitors
