// The contact line: where the free surface of the water meets a wall. The alpha shape joins
// the last surface node to wall nodes up to about alpha h beyond it, so the PFEM domain
// always reaches a little past the water's material edge along a wall (a floor-wetting
// wedge ahead of a dam-break front). Node management must not turn that wedge into water:
// a node inserted at the midpoint of the edge from the last surface node to a wall node
// ahead is a fluid node beyond the water's edge, and repeated at every remesh it walks the
// water along the wall with no flow at all: along the floor (measured on the 2D dam break at
// 10 cells per column width: 0.52 a of the 0.74 a the front advanced by T = 1.2 came from
// such nodes) and up a side wall (water climbing the walls of a tank).
#include "solver/remesh/remesh.hpp"
#include "solver/mesh/measures.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace slidewave {
namespace {

using solver::NodeKind;
using solver::ParticleMesh;
using solver::Vec;

void add_node(ParticleMesh<2>& mesh, const Vec<2>& x, NodeKind kind, double h, const Vec<2>& wall_normal) {
  solver::NodeValues<2> node;
  node.x = x;
  node.kind = kind;
  node.group = kind == NodeKind::fluid ? solver::BoundaryGroup::none : solver::BoundaryGroup::wall;
  node.normal = kind == NodeKind::fluid ? Vec<2>{} : wall_normal;
  node.material = kind == NodeKind::fluid ? 0 : -1;
  node.h = h;
  mesh.nodes.push_back(node);
}

// A block of water at rest against a no-slip wall, its edge along the wall at s = s_edge:
// fluid nodes on a lattice of spacing h from 1.18 h off the wall (the first row a little off
// it, as the nodes of a flowing tongue are), wall nodes every h from s = -0.42 h, so that the
// first wall node beyond the edge is 0.58 h and the next 1.58 h beyond it: the wedge (edge
// node, both wall nodes) passes the alpha test (circumradius 1.1 h) and its side to the far
// wall node is 1.97 h long, stretched by the insertion rule (above 1.63 h). `along` is the
// wall's direction (the floor: +x; a side wall: +y, the water climbing it), `off` points from
// the wall into the water.
ParticleMesh<2> block_on_wall(double h, int length, int rows, const Vec<2>& along, const Vec<2>& off) {
  ParticleMesh<2> mesh;
  mesh.material_names = {"water"};
  const auto at = [&](double s, double n) { return Vec<2>{s * along[0] + n * off[0], s * along[1] + n * off[1]}; };
  for (int i = 0; i <= length; ++i)
    for (int j = 0; j < rows; ++j) add_node(mesh, at(i * h, (1.18 + j) * h), NodeKind::fluid, h, {});
  for (int k = 0; k < 3 * length; ++k)
    add_node(mesh, at((k - 0.42) * h, 0.0), NodeKind::rigid_noslip, h, {-off[0], -off[1]});
  return mesh;
}

// The water's extent along the wall: the largest s = x . along of the meshed fluid nodes.
double water_edge(const ParticleMesh<2>& mesh, const Vec<2>& along) {
  double edge = -1e300;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.kind[i] == NodeKind::fluid && !mesh.nodes.isolated[i])
      edge = std::max(edge, mesh.nodes.x[i][0] * along[0] + mesh.nodes.x[i][1] * along[1]);
  return edge;
}

// Remeshes water at rest ten times with `slidewave run`'s settings (node management on) and
// checks that its edge along the wall stays where it is.
void expect_edge_at_rest(const Vec<2>& along, const Vec<2>& off, const char* wall) {
  const double h = 0.01;
  const int length = 8;
  auto mesh = block_on_wall(h, length, 3, along, off);
  const solver::RemeshSettings settings;
  solver::remesh(mesh, settings);  // the first remesh builds the mesh
  const double edge0 = water_edge(mesh, along);
  ASSERT_NEAR(edge0, length * h, 1e-12);
  std::size_t inserted = 0;
  for (int k = 0; k < 10; ++k) {
    inserted += solver::remesh(mesh, settings).nodes_inserted;
    // The water is at rest: its material edge is where it was. A fluid node beyond it is
    // water the remesher made out of the wall-wetting wedge.
    ASSERT_LE(water_edge(mesh, along), edge0 + 1e-9 * h)
        << wall << ", remesh " << k + 2 << ": the water's edge moved from " << edge0 / h << " h to "
        << water_edge(mesh, along) / h << " h along the wall with no flow (" << inserted << " nodes inserted so far)";
  }
}

TEST(RemeshContactLine, RemeshingWaterAtRestDoesNotMoveItsFrontAlongTheFloor) {
  expect_edge_at_rest({1.0, 0.0}, {0.0, 1.0}, "floor");
}

TEST(RemeshContactLine, RemeshingWaterAtRestDoesNotClimbAWall) {
  expect_edge_at_rest({0.0, 1.0}, {1.0, 0.0}, "side wall");
}

}  // namespace
}  // namespace slidewave

namespace slidewave {
namespace {

// What the remeshes make at a moving contact line (RemeshSettings::wall_touch_distance,
// remesh.hpp "Walls"): the block of water above slides along the floor by a quarter of h
// between two remeshes (the rows of a flow over a floor move so), twelve times, the volume
// correction off. The alpha shape joins the front's lowest node to the floor node ahead of
// it (0.58 h ahead at the start) as it draws near: a wedge of the previous mesh's outside
// made water (2.2% of the block, once per h travelled), which the correction would then take
// from the whole free surface. Returns the volume the rebuilds added, summed over those that
// added (what the correction has to take back), over the block's volume.
double rebuild_gains(double touch) {
  const double h = 0.01;
  auto mesh = block_on_wall(h, 8, 3, {1.0, 0.0}, {0.0, 1.0});
  solver::RemeshSettings settings;
  settings.conserve_volume = false;
  settings.wall_touch_distance = touch;
  solver::remesh(mesh, settings);
  const double volume0 = solver::measure_per_material(mesh)[0];
  double gains = 0.0;
  for (int k = 0; k < 12; ++k) {
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
      if (mesh.nodes.kind[i] == NodeKind::fluid) mesh.nodes.x[i][0] += 0.25 * h;
    const auto stats = solver::remesh(mesh, settings);
    gains += std::max(0.0, stats.volume_rebuilt - stats.volume_before) / volume0;
  }
  return gains;
}

TEST(RemeshContactLine, AFrontSlidingAlongTheFloorDoesNotMakeWaterAheadOfIt) {
  // Measured: 6.6% without the rule (three wedges ahead of the front), 1.1% with it (a cell
  // dropped at the front when it left the previous domain, back at the next remesh when its
  // centroid was inside again). The rear, where the block leaves the floor, loses 2.2% per h
  // with or without the rule (the stretched cells go by the alpha test).
  EXPECT_GT(rebuild_gains(0.0), 0.05) << "without the rule the wedges ahead are water (the test's premise)";
  EXPECT_LT(rebuild_gains(0.6), 0.015)
      << "the rebuilds made water outside the previous mesh at the floor, where no fluid node touches it";
}

}  // namespace
}  // namespace slidewave
