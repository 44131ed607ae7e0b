// solver/time/rigid_surface: which points are under the rigid surface (the below-ground test of
// the escaped nodes on terrain cases).
#include "solver/time/rigid_surface.hpp"

#include <gtest/gtest.h>

#include <vector>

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
