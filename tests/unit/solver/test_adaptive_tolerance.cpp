// K's CG tolerance loosening with the nonlinear iteration (SchemeSettings::
// adaptive_momentum_tolerance, two_step_scheme.cpp momentum_tolerance): the step must end
// where the fixed tolerance ends it, to well within the stop test's e_v, and with fewer CG
// iterations. A 3D water column released from zero pressure, so that the step iterates.
#include "column_meshes.hpp"
#include "solver/time/two_step_scheme.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slidewave::solver {
namespace {

struct StepOutcome {
  StepStatistics stats;
  ParticleMesh<3> mesh;
};

StepOutcome one_step(bool adaptive) {
  const testing::ColumnSpec spec{.width = 0.4, .height = 0.8, .depth = 0.4, .spacing = 0.1};
  StepOutcome outcome{{}, testing::make_column_3d(spec)};
  SchemeSettings<3> settings;
  settings.gravity[2] = -9.81;
  settings.momentum_solver = {linalg::SolverKind::cg_jacobi, 0.1 * settings.velocity_tolerance, 2000};
  settings.adaptive_momentum_tolerance = adaptive;
  TwoStepScheme<3> scheme(testing::water_table(), settings);
  scheme.set_mesh(outcome.mesh);
  outcome.stats = scheme.solve_step(outcome.mesh, 5.0e-3);
  return outcome;
}

TEST(AdaptiveMomentumTolerance, SameStepWithFewerCgIterations) {
  const auto fixed = one_step(false);
  const auto adaptive = one_step(true);
  const auto& a = fixed.mesh.nodes;
  const auto& b = adaptive.mesh.nodes;
  double difference2 = 0.0, speed2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      difference2 += (a.v[i][d] - b.v[i][d]) * (a.v[i][d] - b.v[i][d]);
      speed2 += a.v[i][d] * a.v[i][d];
    }
  // Relative to the stop test's scale, max(|v|, v_floor) (two_step_scheme.cpp, solve_step).
  const double v_floor = std::sqrt(3.0 * static_cast<double>(a.size())) * 9.81 * 5.0e-3;
  const double relative = std::sqrt(difference2) / std::max(std::sqrt(speed2), v_floor);
  std::printf("fixed: %d nonlinear / %d CG iterations; adaptive: %d / %d; velocity difference %.3g of |v|\n",
              fixed.stats.iterations, fixed.stats.momentum_solver_iterations, adaptive.stats.iterations,
              adaptive.stats.momentum_solver_iterations, relative);
  ASSERT_GT(fixed.stats.iterations, 2) << "the test needs a step that iterates";
  EXPECT_TRUE(fixed.stats.converged);
  EXPECT_TRUE(adaptive.stats.converged);
  EXPECT_EQ(adaptive.stats.iterations, fixed.stats.iterations);
  EXPECT_LT(adaptive.stats.momentum_solver_iterations, fixed.stats.momentum_solver_iterations);
  // Each increment's error stays a tenth of what e_v allows: the two ends agree within e_v.
  EXPECT_LT(relative, 1.0e-4);
}

}  // namespace
}  // namespace slidewave::solver
