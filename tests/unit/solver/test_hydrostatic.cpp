// A water column at rest in a tank (the hydrostatic case of issue 3, coarse for CI):
// released from zero pressure, it must settle to p = rho g (H - y) with the nodes at rest
// and its volume kept, every step converging to the scheme's tolerances.
#include "column_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slidewave::solver {
namespace {

struct HydrostaticOutcome {
  double bottom_pressure_error = 1.0;  // |mean bottom p - rho g H| / (rho g H)
  double max_speed_after_1s = 1.0;     // m/s
  double volume_change = 1.0;          // |V(t) - V(0)| / V(0), max over the run
  long steps = 0;
  long loosely_converged_steps = 0;    // accepted under acceptance_factor, not to tolerance
};

template <int Dim>
HydrostaticOutcome run_column(ParticleMesh<Dim> mesh, double height, double end_time, double dt) {
  SchemeSettings<Dim> scheme;
  scheme.gravity[Dim - 1] = -9.81;
  TimeSettings time;
  time.end_time = end_time;
  time.dt = dt;
  PfemSimulation<Dim> simulation(std::move(mesh), testing::water_table(), scheme, time);
  const double volume0 = simulation.volume_per_material()[0];
  HydrostaticOutcome outcome;
  outcome.max_speed_after_1s = 0.0;
  outcome.volume_change = 0.0;
  simulation.run([&](const StepReport& report, const ParticleMesh<Dim>&) {
    if (report.time >= 1.0 - 1e-9) outcome.max_speed_after_1s = std::max(outcome.max_speed_after_1s, report.max_speed);
    outcome.volume_change =
        std::max(outcome.volume_change, std::abs(report.volume_per_material[0] - volume0) / volume0);
    outcome.steps = report.step;
    if (report.scheme.loosely_converged || report.cutbacks > 0) ++outcome.loosely_converged_steps;
    return true;
  });
  // Bottom wall nodes away from the corners (rigid slip nodes with a downward normal).
  const auto& nodes = simulation.mesh().nodes;
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes.kind[i] == NodeKind::rigid_slip && nodes.normal[i][Dim - 1] < -0.5) {
      sum += nodes.p[i];
      ++count;
    }
  const double expected = 1000.0 * 9.81 * height;
  outcome.bottom_pressure_error = std::abs(sum / count - expected) / expected;
  return outcome;
}

TEST(Hydrostatic, Column2dSettlesToRhoGH) {
  testing::ColumnSpec spec;
  spec.width = 0.5;
  spec.height = 1.0;
  spec.spacing = 0.05;
  const auto outcome = run_column<2>(testing::make_column_2d(spec), spec.height, 2.0, 5.0e-3);
  std::printf("2D: bottom pressure error %.3g, max speed after 1 s %.3g m/s, volume change %.3g, %ld steps, %ld not "
              "converged to tolerance\n",
              outcome.bottom_pressure_error, outcome.max_speed_after_1s, outcome.volume_change, outcome.steps,
              outcome.loosely_converged_steps);
  EXPECT_LT(outcome.bottom_pressure_error, 0.01);
  EXPECT_LT(outcome.max_speed_after_1s, 5.0e-3);
  EXPECT_LT(outcome.volume_change, 1.0e-3);
  EXPECT_EQ(outcome.loosely_converged_steps, 0);  // every step to e_v, e_p without cut-backs
}

TEST(Hydrostatic, Column3dSettlesToRhoGH) {
  // Coarse for CI: 0.3 x 0.3 x 1 m column, h = 0.1 m, free-slip walls on five sides.
  testing::ColumnSpec spec;
  spec.width = 0.3;
  spec.depth = 0.3;
  spec.height = 1.0;
  spec.spacing = 0.1;
  const auto outcome = run_column<3>(testing::make_column_3d(spec), spec.height, 2.0, 5.0e-3);
  std::printf("3D: bottom pressure error %.3g, max speed after 1 s %.3g m/s, volume change %.3g, %ld steps, %ld not "
              "converged to tolerance\n",
              outcome.bottom_pressure_error, outcome.max_speed_after_1s, outcome.volume_change, outcome.steps,
              outcome.loosely_converged_steps);
  EXPECT_LT(outcome.bottom_pressure_error, 0.01);
  EXPECT_LT(outcome.max_speed_after_1s, 5.0e-3);
  EXPECT_LT(outcome.volume_change, 1.0e-3);
  EXPECT_EQ(outcome.loosely_converged_steps, 0);  // every step to e_v, e_p without cut-backs
}

}  // namespace
}  // namespace slidewave::solver
