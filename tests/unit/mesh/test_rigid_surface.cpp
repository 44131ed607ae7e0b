// solver/time/rigid_surface: which points are under the rigid surface (the below-ground test of
// the escaped nodes on terrain cases).
#include "solver/time/rigid_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/mesh/geometry.hpp"

namespace slidewave {
namespace {

using Face3 = solver::RigidSurface<3>::Face;

// A valley floor z = 0.1 x on [0, 10] x [0, 10] (two triangles), and on it a dam: a box
// x in [4, 5], z up to 3, whose crest and vertical faces are rigid too (the floor under the
// dam is not, as prep cuts it out).
std::vector<Face3> valley_with_dam() {
  std::vector<Face3> faces;
  auto quad = [&](solver::Vec<3> a, solver::Vec<3> b, solver::Vec<3> c, solver::Vec<3> d) {
    faces.push_back({a, b, c});
    faces.push_back({a, c, d});
  };
  auto floor = [](double x, double y) { return solver::Vec<3>{x, y, 0.1 * x}; };
  quad(floor(0, 0), floor(4, 0), floor(4, 10), floor(0, 10));
  quad(floor(5, 0), floor(10, 0), floor(10, 10), floor(5, 10));
  quad({4, 0, 3}, {5, 0, 3}, {5, 10, 3}, {4, 10, 3});                 // crest
  quad(floor(4, 0), floor(4, 10), {4, 10, 3}, {4, 0, 3});             // upstream face (vertical)
  quad(floor(5, 0), {5, 0, 3}, {5, 10, 3}, floor(5, 10));             // downstream face
  return faces;
}

TEST(RigidSurface, PointsUnderTheTerrainOrInsideTheDamAreBelow) {
  const solver::RigidSurface<3> ground(valley_with_dam(), 0.05);
  EXPECT_EQ(ground.size(), 6u) << "the vertical faces have no plan area and are left out";
  EXPECT_FALSE(ground.below({2.0, 3.0, 1.0}));   // in the lake, above the floor (0.2)
  EXPECT_TRUE(ground.below({2.0, 3.0, -0.5}));   // under the floor
  EXPECT_FALSE(ground.below({2.0, 3.0, 0.18}));  // 0.02 under it: within the depth, at the wall
  EXPECT_TRUE(ground.below({4.5, 3.0, 1.0}));    // inside the dam
  EXPECT_FALSE(ground.below({4.5, 3.0, 3.5}));   // over the crest
  EXPECT_FALSE(ground.below({7.0, 5.0, 1.0}));   // downstream, above the floor (0.7)
  EXPECT_TRUE(ground.below({7.0, 5.0, 0.0}));
  EXPECT_FALSE(ground.below({12.0, 5.0, -5.0})) << "outside the surface's plan nothing is below";
  // Under an edge shared by two triangles (the diagonal of the first quad, from (0, 0) to
  // (4, 10)) and under a node of four: counted once, not twice.
  EXPECT_TRUE(ground.below({2.0, 5.0, -1.0}));
  EXPECT_TRUE(ground.below({0.0, 0.0, -1.0}));
}

TEST(RigidSurface, ANodeUnderTheFloorIsLiftedOntoItWithoutItsVelocityIntoIt) {
  const solver::RigidSurface<3> ground(valley_with_dam(), 0.05);
  solver::Nodes<3> nodes;
  solver::NodeValues<3> node;
  node.h = 1.0;
  node.x = {2.0, 3.0, -0.5};  // under the floor z = 0.2 there
  node.v = {1.0, 2.0, -3.0};
  nodes.push_back(node);
  node.x = {2.0, 3.0, 1.0};  // in the lake: stays
  nodes.push_back(node);
  node.kind = solver::NodeKind::rigid_noslip;
  node.x = {2.0, 3.0, -0.5};  // rigid nodes are never moved
  nodes.push_back(node);
  EXPECT_EQ(solver::lift_fluid_nodes(ground, nodes, 0.05), 1u);
  // (1e-8: the ray goes up from a point moved off the plan by 3e-9, on a slope of 0.1)
  EXPECT_NEAR(nodes.x[0][2], 0.2 + 0.05, 1e-8);
  // The floor's normal is (-0.1, 0, 1) / |.|: no velocity into it is left, the rest is kept.
  const solver::Vec<3> n{-0.1 / std::sqrt(1.01), 0.0, 1.0 / std::sqrt(1.01)};
  EXPECT_NEAR(solver::dot(nodes.v[0], n), 0.0, 1e-12);
  EXPECT_NEAR(nodes.v[0][1], 2.0, 1e-12);
  EXPECT_EQ(nodes.x[1][2], 1.0);
  EXPECT_EQ(nodes.x[2][2], -0.5);
}

TEST(RigidSurface, ASlopeIn2D) {
  using Face2 = solver::RigidSurface<2>::Face;
  const std::vector<Face2> faces{{solver::Vec<2>{0.0, 0.0}, solver::Vec<2>{1.0, 1.0}},
                                 {solver::Vec<2>{1.0, 1.0}, solver::Vec<2>{2.0, 1.0}}};
  const solver::RigidSurface<2> ground(faces, 0.01);
  EXPECT_TRUE(ground.below({0.5, 0.2}));
  EXPECT_FALSE(ground.below({0.5, 0.8}));
  EXPECT_TRUE(ground.below({1.0, 0.5})) << "under the shared end: one face counts";
  EXPECT_FALSE(ground.below({1.5, 1.5}));
}

}  // namespace
}  // namespace slidewave
