// EscapeDomain::node_share: what an escaping node counts, its elements whole or its share.
#include "solver/time/escaped_nodes.hpp"

#include <gtest/gtest.h>

namespace slidewave {
namespace {

// Two unit right triangles sharing the diagonal of the unit square, a wall node at each end of
// the floor, and one fluid node (index 3) outside the box given to the escape domain.
solver::ParticleMesh<2> square_with_a_leaving_corner() {
  solver::ParticleMesh<2> mesh;
  mesh.material_names = {"water"};
  auto add = [&](solver::Vec<2> x, solver::NodeKind kind) {
    solver::NodeValues<2> node;
    node.x = x;
    node.kind = kind;
    node.material = kind == solver::NodeKind::fluid ? 0 : -1;
    node.h = 1.0;
    mesh.nodes.push_back(node);
  };
  add({0.0, 0.0}, solver::NodeKind::rigid_noslip);
  add({1.0, 0.0}, solver::NodeKind::rigid_noslip);
  add({0.0, 1.0}, solver::NodeKind::fluid);
  add({1.0, 1.0}, solver::NodeKind::fluid);
  mesh.elements.nodes = {{0, 1, 2}, {1, 3, 2}};
  mesh.elements.material = {0, 0};
  return mesh;
}

TEST(EscapedNodes, ALeavingNodeCountsItsElementsWholeOrItsShare) {
  for (const bool share : {false, true}) {
    auto mesh = square_with_a_leaving_corner();
    solver::EscapeDomain<2> domain;
    domain.enabled = true;
    domain.lower = {-0.5, -0.5};
    domain.upper = {0.9, 2.0};  // node 3 at x = 1 is outside
    domain.node_share = share;
    const auto result = solver::remove_escaped_nodes(mesh, domain, 1);
    EXPECT_EQ(result.removed, 1u);
    // Node 3 is in the second triangle only (area 0.5): whole 0.5, its share 0.5 / 3.
    EXPECT_NEAR(result.volume_per_material[0], share ? 0.5 / 3.0 : 0.5, 1e-12);
    EXPECT_EQ(mesh.elements.size(), 1u) << "the element that held it is dropped either way";
  }
}

}  // namespace
}  // namespace slidewave
