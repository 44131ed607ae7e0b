// Wall contact (solver/mesh/wall_contact.hpp): a fluid node never passes through a rigid wall.
//
// End to end, from an input mesh as prep writes it: a puddle of water in a tank and, above
// its `terrain` floor, three nodes of a sliver of water that the alpha shape drops, so that they
// fall ballistically with no element to hold them (what the tail of cases/sliding-block did
// once its elements at the bed turned to slivers). Without the contact they fell through
// the floor; with it they stop on it and stay there. Then the geometry of the crossing test
// itself, in 2D (the vertex two faces share) and 3D.
#include "formats/msh_file.hpp"
#include "solver/mesh/mesh_from_msh.hpp"
#include "solver/mesh/wall_contact.hpp"
#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slidewave::solver {
namespace {

// A tank: floor y = 0 from x = 0 to 2 (`terrain`, nodes every 0.1 m) between two `wall`s 0.5 m
// high; a water puddle 5 cm deep on x in [1.6, 1.9]; a flat sliver of water 0.3 m above the
// floor at x ~ 0.2, which the alpha shape drops: its three nodes fly ballistically.
formats::MshFile tank_with_puddle_and_drops() {
  formats::MshFile msh;
  msh.physical_groups = {{1, 1, "terrain"}, {1, 2, "wall"}, {2, 3, "water"}};
  msh.entity_physical_tags[{1, 1}] = {1};
  msh.entity_physical_tags[{1, 2}] = {2};
  msh.entity_physical_tags[{2, 3}] = {3};
  const auto add_node = [&](double x, double y) {
    msh.nodes.push_back({x, y, 0.0});
    msh.node_tags.push_back(static_cast<std::int64_t>(msh.nodes.size()));
    return static_cast<int>(msh.nodes.size() - 1);
  };
  const auto line = [&](int a, int b, int entity) {
    msh.lines.nodes.insert(msh.lines.nodes.end(), {a, b});
    msh.lines.entity_tag.push_back(entity);
  };
  const auto triangle = [&](int a, int b, int c) {
    msh.triangles.nodes.insert(msh.triangles.nodes.end(), {a, b, c});
    msh.triangles.entity_tag.push_back(3);
  };
  std::vector<int> floor;
  for (int i = 0; i <= 20; ++i) floor.push_back(add_node(0.1 * i, 0.0));
  for (int i = 0; i < 20; ++i) line(floor[i], floor[i + 1], 1);
  for (const double x : {0.0, 2.0}) {
    int below = x == 0.0 ? floor.front() : floor.back();
    for (int j = 1; j <= 5; ++j) {
      const int node = add_node(x, 0.1 * j);
      line(below, node, 2);
      below = node;
    }
  }
  std::vector<int> top;
  for (int i = 16; i <= 19; ++i) top.push_back(add_node(0.1 * i, 0.05));
  for (int k = 0; k < 3; ++k) {
    triangle(floor[16 + k], floor[17 + k], top[k + 1]);
    triangle(floor[16 + k], top[k + 1], top[k]);
  }
  triangle(add_node(0.15, 0.3), add_node(0.25, 0.3), add_node(0.20, 0.3005));
  return msh;
}

TEST(WallContact, DropsDoNotFallThroughTheFloor) {
  const auto msh = tank_with_puddle_and_drops();
  ParticleMesh<2> mesh = particle_mesh_from_msh<2>(msh, {{"water", 0, {}}}, {"water"});
  ASSERT_EQ(mesh.walls.size(), 30u);
  MaterialTable water;
  water.materials.push_back(Material{});
  SchemeSettings<2> scheme;
  scheme.gravity = {0.0, -9.81};
  TimeSettings time;
  time.end_time = 0.5;  // the drops reach the floor at 0.25 s
  time.dt = 5.0e-3;
  time.threads = 1;
  // No node insertion: the three drop nodes stay the only fluid nodes left of x = 0.5.
  RemeshSettings remesh_settings;
  remesh_settings.manage_nodes = false;
  const auto remesher = [remesh_settings](ParticleMesh<2>& m) { remesh<2>(m, remesh_settings); };
  PfemSimulation<2> simulation(std::move(mesh), water, scheme, time, remesher);
  std::size_t contacts = 0;
  double lowest = 1.0;
  simulation.run([&](const StepReport& report, const ParticleMesh<2>& m) {
    contacts += report.wall_contacts;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (m.nodes.kind[i] == NodeKind::fluid) lowest = std::min(lowest, m.nodes.x[i][1]);
    return true;
  });
  // The drops hit the floor at 2.4 m/s; whether they then rest or bounce (on the elements
  // they form with the floor nodes) is the scheme's; through the floor they must not go.
  EXPECT_GT(lowest, 0.0) << "a fluid node was below the floor at the end of a step";
  EXPECT_GT(contacts, 0u) << "the drops never met the floor: the test lost its point";
  std::size_t fluid = 0;
  for (const auto kind : simulation.mesh().nodes.kind) fluid += kind == NodeKind::fluid ? 1 : 0;
  EXPECT_EQ(fluid, 7u);  // puddle top (4) and drops (3): none lost
}

// The remesher's volume correction moves free-surface nodes along their outward normal, which
// on the underside of a film lifting off the bed points into the bed. A water block 0.2 m x
// 0.1 m (h = 2.5 cm) whose bottom row lies 2.5 mm (0.1 h) above a floor much coarser than the
// water (its two nodes 1.2 m apart, as the terrain under a fine lake): no element joins the
// block to it, its bottom row is free surface. A top node pulled up 3 h stretches its
// elements, which the rebuild drops: the correction gives back their area with offsets up
// to 0.25 h per node, more than the bottom row's 0.1 h to the floor. Without the wall bounds
// the bottom row went through the floor (to -0.03 h); with them it stops at the contact's
// clearance, 0.05 h off the floor, and the other surface nodes carry its share.
struct CorrectedBlock {
  double lowest = 1.0;        // lowest fluid node after the correction
  double volume_error = 0.0;  // |after - before| / before of the remesh
  std::size_t wall_contacts = 0;
};

CorrectedBlock correct_block_above_floor(bool with_walls) {
  const double h = 0.025, gap = 0.1 * h;
  ParticleMesh<2> mesh;
  mesh.material_names = {"water"};
  const auto add = [&](double x, double y, NodeKind kind) {
    NodeValues<2> node;
    node.x = {x, y};
    node.kind = kind;
    node.group = kind == NodeKind::fluid ? BoundaryGroup::none : BoundaryGroup::terrain;
    node.normal = kind == NodeKind::fluid ? Vec<2>{} : Vec<2>{0.0, -1.0};
    node.material = kind == NodeKind::fluid ? 0 : -1;
    node.h = h;
    mesh.nodes.push_back(node);
  };
  add(-0.5, 0.0, NodeKind::rigid_noslip);
  add(0.7, 0.0, NodeKind::rigid_noslip);
  mesh.walls.corners.push_back({Vec<2>{-0.5, 0.0}, Vec<2>{0.7, 0.0}});
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 8; ++i) add(h * i, gap + h * j, NodeKind::fluid);
  if (!with_walls) mesh.walls = {};
  RemeshSettings settings;
  settings.manage_nodes = false;  // the correction alone
  remesh<2>(mesh, settings);      // builds the mesh the next remesh restores the volume of
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)  // the middle node of the top row
    if (mesh.nodes.kind[i] == NodeKind::fluid && std::abs(mesh.nodes.x[i][0] - 4 * h) < 1e-9 &&
        std::abs(mesh.nodes.x[i][1] - (gap + 4 * h)) < 1e-9)
      mesh.nodes.x[i][1] += 3.0 * h;
  mesh.nodes.x_old = mesh.nodes.x;
  const auto stats = remesh<2>(mesh, settings);
  CorrectedBlock result;
  result.volume_error = std::abs(stats.volume_after - stats.volume_before) / stats.volume_before;
  result.wall_contacts = stats.wall_contacts;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.kind[i] == NodeKind::fluid) result.lowest = std::min(result.lowest, mesh.nodes.x[i][1]);
  return result;
}

TEST(WallContact, TheRemeshersVolumeCorrectionStopsAtTheWallAndStillRestoresTheVolume) {
  const auto without = correct_block_above_floor(false);
  ASSERT_LT(without.lowest, 0.0) << "the correction never reached the floor: the test lost its point";
  const auto with = correct_block_above_floor(true);
  EXPECT_GT(with.wall_contacts, 0u);
  EXPECT_NEAR(with.lowest, WallContact<2>{}.clearance * 0.025, 1e-12) << "the bottom row did not stop at its clearance";
  EXPECT_LT(with.volume_error, 1e-6) << "the stopped nodes' share of the volume was not carried by the others";
  std::printf("without walls: lowest %.3g m, volume error %.2e; with: lowest %.3g m, volume error %.2e, %zu stopped\n",
              without.lowest, without.volume_error, with.lowest, with.volume_error, with.wall_contacts);
}

TEST(WallContact, PathThroughTheVertexOfTwoFacesIsStopped2D) {
  WallFaces<2> walls;
  walls.corners = {{Vec<2>{0.0, 0.0}, Vec<2>{1.0, 0.0}}, {Vec<2>{1.0, 0.0}, Vec<2>{2.0, 0.0}}};
  const WallContact<2> contact(walls);
  Nodes<2> nodes;
  NodeValues<2> node;
  node.x = {1.0, -0.1};  // came from (1, 0.1): straight through the shared vertex
  node.v = {0.0, -2.0};
  node.h = 0.1;
  nodes.push_back(node);
  node.x = {1.5, 0.05};  // moved but stayed above the wall: untouched
  nodes.push_back(node);
  const std::vector<Vec<2>> from{{1.0, 0.1}, {1.5, 0.2}};
  EXPECT_EQ(contact.keep_on_fluid_side(from, nodes), 1u);
  EXPECT_NEAR(nodes.x[0][0], 1.0, 1e-12);
  EXPECT_NEAR(nodes.x[0][1], contact.clearance * 0.1, 1e-12);
  EXPECT_NEAR(nodes.v[0][1], 0.0, 1e-12);  // the motion into the wall is gone
  EXPECT_NEAR(nodes.x[1][1], 0.05, 1e-15);
  EXPECT_NEAR(nodes.v[1][1], -2.0, 1e-15);
}

TEST(WallContact, NodeUnderATerrainTriangleStaysUnderAndOneAboveStaysAbove3D) {
  // Fluid may lie on either side of a wall: the side kept is the one the node came from.
  WallFaces<3> walls;
  walls.corners = {{Vec<3>{0, 0, 0}, Vec<3>{1, 0, 0}, Vec<3>{0, 1, 0}}};
  const WallContact<3> contact(walls);
  Nodes<3> nodes;
  NodeValues<3> node;
  node.h = 0.2;
  node.v = {0.5, 0.0, 3.0};
  node.x = {0.3, 0.2, 0.1};  // from below, up through the triangle
  nodes.push_back(node);
  node.v = {0.0, 0.0, -1.0};
  node.x = {0.7, 0.7, -0.1};  // from above, down next to the triangle (outside it): free
  nodes.push_back(node);
  const std::vector<Vec<3>> from{{0.2, 0.2, -0.1}, {0.7, 0.7, 0.1}};
  EXPECT_EQ(contact.keep_on_fluid_side(from, nodes), 1u);
  EXPECT_LT(nodes.x[0][2], 0.0);
  EXPECT_NEAR(nodes.x[0][2], -contact.clearance * 0.2, 1e-12);
  EXPECT_NEAR(nodes.x[0][0], 0.25, 1e-12);  // at the crossing point of its path
  EXPECT_NEAR(nodes.v[0][2], 0.0, 1e-12);
  EXPECT_NEAR(nodes.v[0][0], 0.5, 1e-12);   // the tangential motion stays
  EXPECT_NEAR(nodes.x[1][2], -0.1, 1e-15);
}

}  // namespace
}  // namespace slidewave::solver
