// Probes interpolate the P1 fields in the element that holds them; gauges read the water
// column on a vertical. Linear fields are reproduced exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/monitors/probes.hpp"
#include "synthetic_mesh.hpp"

namespace slidewave::solver::monitors {
namespace {

using testing::box_mesh;
const std::vector<MaterialRole> kRoles{MaterialRole::water, MaterialRole::slide};

TEST(Probes, HydrostaticPressureAndLinearVelocityAreInterpolatedExactly) {
  // Water at rest 6 m deep: p = rho g (6 - z); a linear velocity field v = (z, x, -y)/10.
  auto mesh = box_mesh<3>({0, 0, 0}, {10, 8, 6}, {5, 4, 3}, 0);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const auto& x = mesh.nodes.x[i];
    mesh.nodes.p[i] = 1000.0 * 9.81 * (6.0 - x[2]);
    mesh.nodes.v[i] = {x[2] / 10, x[0] / 10, -x[1] / 10};
  }
  ProbeSampler<3> sampler({{"deep", {3.3, 2.7, 1.1}, false},
                           {"air", {3.3, 2.7, 7.0}, false},
                           {"gauge", {4.1, 5.9, 0.0}, true},
                           {"dry_gauge", {14.0, 5.0, 0.0}, true}},
                          kRoles);
  const auto values = sampler.sample(mesh);
  EXPECT_NEAR(values[0].pressure, 1000.0 * 9.81 * (6.0 - 1.1), 1e-6);
  EXPECT_NEAR(values[0].velocity[0], 0.11, 1e-12);
  EXPECT_NEAR(values[0].velocity[1], 0.33, 1e-12);
  EXPECT_NEAR(values[0].velocity[2], -0.27, 1e-12);
  EXPECT_EQ(values[0].material, 0);
  EXPECT_TRUE(std::isnan(values[1].pressure));
  EXPECT_TRUE(std::isnan(values[1].velocity[0]));
  EXPECT_NEAR(values[2].surface_elevation, 6.0, 1e-12);
  EXPECT_NEAR(values[2].depth, 6.0, 1e-12);
  EXPECT_TRUE(std::isnan(values[3].surface_elevation));
  EXPECT_EQ(values[3].depth, 0.0);
}

TEST(Probes, TwoDimensionalGaugeFollowsAWave) {
  // A 2D water layer whose surface is y = 2 + 0.1 sin(x): the gauge at x0 reads it to the
  // P1 interpolation error between nodes 0.25 m apart.
  auto mesh = box_mesh<2>({0, 0}, {10, 1}, {40, 4}, 0);
  for (auto& x : mesh.nodes.x) x[1] *= 2.0 + 0.1 * std::sin(x[0]);
  ProbeSampler<2> sampler({{"g", {3.0, 0.0, 0.0}, true}, {"p", {3.0, 1.0, 0.0}, false}}, kRoles);
  const auto values = sampler.sample(mesh);
  EXPECT_NEAR(values[0].surface_elevation, 2.0 + 0.1 * std::sin(3.0), 1e-3);
  EXPECT_NEAR(values[0].depth, values[0].surface_elevation, 1e-12);
  EXPECT_EQ(values[1].material, 0);
}

}  // namespace
}  // namespace slidewave::solver::monitors
