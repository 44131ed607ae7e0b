// The map envelopes see the water column of each raster cell through the mesh: tests with
// water bodies whose surface, depth and timing are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/monitors/envelopes.hpp"
#include "synthetic_mesh.hpp"

namespace slidewave::solver::monitors {
namespace {

using testing::box_mesh;

const std::vector<MaterialRole> kRoles{MaterialRole::water, MaterialRole::slide};

// A 40 x 30 m raster of 2 m cells whose north-west corner is at (-10, 24.5).
OutputGrid grid_2m() {
  OutputGrid g;
  g.west = -10.0;
  g.north = 24.5;  // cell centres off the edges of the test bodies
  g.cell_size = 2.0;
  g.nx = 20;
  g.ny = 15;
  g.bed.assign(g.cell_count(), 0.0);
  return g;
}

TEST(Envelopes, SlopingSurfaceGivesItsElevationAndDepthPerCell) {
  // A water body on a flat bed at z = 100 with a sloping surface z = 103 + 0.05 x: the
  // nodes of the top layer are lifted so that the surface is that plane (linear, so the
  // P1 mesh holds it exactly).
  auto mesh = box_mesh<3>({0, 0, 100}, {20, 10, 101}, {10, 5, 2}, 0);
  for (auto& x : mesh.nodes.x) x[2] = 100.0 + (x[2] - 100.0) * (3.0 + 0.05 * x[0]);
  EnvelopeAccumulator acc(grid_2m(), kRoles, 0.01);
  acc.accumulate(mesh, 0.0);
  const auto& maps = acc.maps();
  const OutputGrid& g = maps.grid;
  int wet = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_centre(i), y = g.y_centre(j);
      const std::size_t c = g.index(i, j);
      const bool inside = x > 0 && x < 20 && y > 0 && y < 10;
      if (!inside) {
        EXPECT_TRUE(std::isnan(maps.eta_max[c])) << "cell " << i << "," << j;
        EXPECT_EQ(maps.initial_h[c], 0.0);
        continue;
      }
      ++wet;
      EXPECT_NEAR(maps.eta_max[c], 103.0 + 0.05 * x, 1e-9);
      EXPECT_NEAR(maps.h_max[c], 3.0 + 0.05 * x, 1e-9);
      EXPECT_NEAR(maps.initial_h[c], 3.0 + 0.05 * x, 1e-9);
      EXPECT_EQ(maps.arrival_time[c], 0.0);
    }
  EXPECT_EQ(wet, 10 * 5);  // the 2 m cells whose centres are inside the 20 x 10 m body
}

TEST(Envelopes, MovingBlockGivesArrivalTimeAndMaxSpeed) {
  // A 4 m cube of water moving east at 1 m/s for 20 s: a cell centred at x is first wet
  // when the front (x = 4 + t) passes it, at t = x - 4 (to within one step), it stays wet
  // for 4 s, and its max speed is 1 m/s.
  auto mesh = box_mesh<3>({0, 0, 0}, {4, 4, 4}, {4, 4, 4}, 0);
  EnvelopeAccumulator acc(grid_2m(), kRoles, 0.01);
  const double dt = 0.1;
  testing::set_velocity<3>(mesh, [](const Vec<3>&) { return Vec<3>{1, 0, 0}; });
  acc.accumulate(mesh, 0.0);
  for (int s = 1; s <= 200; ++s) {
    testing::advance<3>(mesh, [](const Vec<3>&) { return Vec<3>{1, 0, 0}; }, dt);
    acc.accumulate(mesh, s * dt);
  }
  const auto& maps = acc.maps();
  const OutputGrid& g = maps.grid;
  const int row = 11;  // y centre = 24.5 - 23 = 1.5, inside the block's span y in [0, 4]
  for (int i = 0; i < g.nx; ++i) {
    const double x = g.x_centre(i);
    const std::size_t c = g.index(i, row);
    if (x < 0.0 || x > 24.0) {
      EXPECT_TRUE(std::isnan(maps.arrival_time[c])) << "x " << x;
      continue;
    }
    EXPECT_NEAR(maps.arrival_time[c], std::max(0.0, x - 4.0), dt + 1e-9) << "x " << x;
    EXPECT_NEAR(maps.speed_max[c], 1.0, 1e-12);
    EXPECT_NEAR(maps.h_max[c], 4.0, 1e-9);
    EXPECT_NEAR(maps.eta_max[c], 4.0, 1e-9);
    // The runup of a moving body: cells it reached later were not wet initially.
    EXPECT_EQ(maps.initial_h[c] > 0.0, x < 4.0) << "x " << x;
  }
}

TEST(Envelopes, SlideThicknessMaxFinalAndWaterOnTopOfIt) {
  // A slide 3 m thick with 2 m of water on top. Then the slide thins to 1 m (its top
  // nodes come down): slide_h_max keeps 3 m, the deposit is 1 m; the water depth is
  // measured from the slide surface, not from the bed.
  auto slide = box_mesh<3>({0, 0, 0}, {10, 10, 3}, {5, 5, 3}, 1);
  auto mesh = slide;
  testing::append(mesh, box_mesh<3>({0, 0, 3}, {10, 10, 5}, {5, 5, 2}, 0));
  EnvelopeAccumulator acc(grid_2m(), kRoles, 0.01);
  acc.accumulate(mesh, 0.0);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.material[i] == 1) mesh.nodes.x[i][2] *= 1.0 / 3.0;
  // The water falls with the slide top (its lowest layer sits on it).
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.material[i] == 0) mesh.nodes.x[i][2] -= 2.0;
  acc.accumulate(mesh, 5.0);
  const auto& maps = acc.maps();
  const std::size_t c = maps.grid.index(8, 9);  // centre (7, 5.5): inside
  EXPECT_NEAR(maps.slide_h_initial[c], 3.0, 1e-9);
  EXPECT_NEAR(maps.slide_h_max[c], 3.0, 1e-9);
  EXPECT_NEAR(maps.slide_h_final[c], 1.0, 1e-9);
  EXPECT_NEAR(maps.h_max[c], 2.0, 1e-9);
  EXPECT_NEAR(maps.eta_max[c], 5.0, 1e-9);
  EXPECT_EQ(maps.time_of_h_max[c], 0.0);  // the depth never grew after t = 0
  EXPECT_EQ(maps.last_time, 5.0);
}

TEST(Envelopes, IsolatedNodesAreNotWater) {
  // Nodes that belong to no element (spray) do not wet a cell.
  ParticleMesh<3> mesh = box_mesh<3>({0, 0, 0}, {2, 2, 2}, {1, 1, 1}, 0);
  mesh.elements.nodes.clear();
  mesh.elements.material.clear();
  EnvelopeAccumulator acc(grid_2m(), kRoles, 0.01);
  acc.accumulate(mesh, 0.0);
  ASSERT_EQ(acc.maps().eta_max.size(), grid_2m().cell_count()) << "an empty map would pass the loop below";
  for (double v : acc.maps().eta_max) EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace slidewave::solver::monitors
