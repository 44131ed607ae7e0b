// Cost of the run monitors per step (issue 6: envelope accumulation must stay below 5% of
// the step time on a 3D case).
//
// BM_MonitorsVsSchemeStep: on one 3D water column, each iteration runs one step of the PFEM
// scheme and then one monitor sample (maps on a raster as fine as the mesh, 8 sections, 10
// probes and gauges), timing both: the counter `monitor_fraction` is their ratio measured in
// the same run, so machine noise hits both alike.
// BM_MonitorsRealisticMesh: the monitors alone on a Vajont-like mesh (about 100 000 nodes,
// 530 000 tetrahedra, 10 m elements on a 10 m raster); `fraction_of_target_step` compares
// them with the solver's target of 0.06 s per step per 1000 nodes. Counters use CPU time
// (the machine is shared: wall time includes waiting for a core).
#include <benchmark/benchmark.h>

#include <fmt/format.h>

#include <chrono>

#include "solver/monitors/run_monitors.hpp"
#include "tests/unit/monitors/synthetic_mesh.hpp"
#include "tests/unit/solver/column_meshes.hpp"

namespace slidewave::solver::monitors {
namespace {

using Clock = std::chrono::steady_clock;

// Monitors over a domain [x0, x1] x [y0, y1] with raster cell `cell`: the maps, 8 sections
// across x (like sections A-H of the paper), 5 point probes and 5 gauges.
MonitorSpec spec_over(double x0, double x1, double y0, double y1, double z_mid, double cell) {
  MonitorSpec spec;
  spec.roles = {MaterialRole::water, MaterialRole::slide};
  OutputGrid grid;
  grid.west = x0;
  grid.north = y1;
  grid.cell_size = cell;
  grid.nx = static_cast<int>((x1 - x0) / cell);
  grid.ny = static_cast<int>((y1 - y0) / cell);
  grid.bed.assign(grid.cell_count(), 0.0);
  spec.grid = grid;
  for (int k = 0; k < 8; ++k) {
    const double x = x0 + (k + 0.5) * (x1 - x0) / 8;
    spec.sections.push_back({fmt::format("S{}", k), {{x, y0 - 1}, {x + 0.1 * (x1 - x0), y1 + 1}}, cell});
  }
  for (int k = 0; k < 5; ++k) {
    const double x = x0 + (k + 0.5) * (x1 - x0) / 5, y = 0.5 * (y0 + y1);
    spec.probes.push_back({fmt::format("P{}", k), {x, y, z_mid}, false});
    spec.probes.push_back({fmt::format("G{}", k), {x, y, 0.0}, true});
  }
  return spec;
}

void BM_MonitorsVsSchemeStep(benchmark::State& state) {
  solver::testing::ColumnSpec column;
  column.width = 0.6;
  column.depth = 0.6;
  column.height = 0.6;
  column.spacing = 0.6 / static_cast<double>(state.range(0));
  SchemeSettings<3> scheme;
  scheme.gravity[2] = -9.81;
  TimeSettings time;
  time.end_time = 1e9;
  time.dt = 2e-3;
  PfemSimulation<3> simulation(solver::testing::make_column_3d(column), solver::testing::water_table(), scheme, time);
  RunMonitors<3> monitors(spec_over(-0.05, 0.65, -0.05, 0.65, 0.3, column.spacing));
  double step_seconds = 0.0, monitor_seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    simulation.step();
    const auto t1 = Clock::now();
    auto row = monitors.sample(simulation.mesh(), simulation.time());
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(row.data());
    step_seconds += std::chrono::duration<double>(t1 - t0).count();
    monitor_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["nodes"] = static_cast<double>(simulation.mesh().nodes.size());
  state.counters["elements"] = static_cast<double>(simulation.mesh().elements.size());
  state.counters["step_s"] = step_seconds / n;
  state.counters["monitor_s"] = monitor_seconds / n;
  state.counters["monitor_fraction"] = monitor_seconds / step_seconds;
}
BENCHMARK(BM_MonitorsVsSchemeStep)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_MonitorsRealisticMesh(benchmark::State& state) {
  // 1 km x 1 km x 90 m of water in 10 m elements.
  const int n = static_cast<int>(state.range(0));
  auto mesh = testing::box_mesh<3>({0, 0, 0}, {10.0 * n, 10.0 * n, 90}, {n, n, 9}, 0);
  testing::set_velocity<3>(mesh, [](const Vec<3>& x) { return Vec<3>{1e-3 * x[1], -1e-3 * x[0], 0.1}; });
  RunMonitors<3> monitors(spec_over(0, 10.0 * n, 0, 10.0 * n, 45.0, 10.0));
  double t = 0.0;
  for (auto _ : state) {
    auto row = monitors.sample(mesh, t);
    benchmark::DoNotOptimize(row.data());
    t += 0.01;
  }
  const double nodes = static_cast<double>(mesh.nodes.size());
  state.counters["nodes"] = nodes;
  state.counters["elements"] = static_cast<double>(mesh.elements.size());
  state.counters["per_1000_nodes_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * nodes / 1000.0, benchmark::Counter::kIsRate |
                                                                                     benchmark::Counter::kInvert);
  // Seconds per step divided by the target solve time of the step (0.06 s per 1000 nodes).
  state.counters["fraction_of_target_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 0.06 * nodes / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MonitorsRealisticMesh)->Arg(50)->Arg(99)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace slidewave::solver::monitors

BENCHMARK_MAIN();
