// Small remeshed PFEM states for the output tests: a perturbed 2D or 3D lattice of fluid
// nodes on a rigid floor, with non-trivial fields so that every dataset has content.
#pragma once

#include <random>

#include "solver/mesh/particle_mesh.hpp"
#include "solver/remesh/remesh.hpp"

namespace slidewave::test {

template <int Dim>
solver::ParticleMesh<Dim> sample_mesh(int n, unsigned seed, double shift = 0.0) {
  solver::ParticleMesh<Dim> mesh;
  mesh.material_names = {"water", "slide"};
  auto& nodes = mesh.nodes;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  const double h = 1.0 / n;
  const int total = Dim == 2 ? (n + 1) * (n + 1) : (n + 1) * (n + 1) * (n + 1);
  for (int k = 0; k < total; ++k) {
    std::array<int, 3> i{k % (n + 1), (k / (n + 1)) % (n + 1), k / ((n + 1) * (n + 1))};
    const bool floor = i[Dim - 1] == 0;
    solver::Vec<Dim> x{};
    for (int d = 0; d < Dim; ++d) x[d] = i[d] * h + (floor ? 0.0 : jitter(random) * h) + (d == 0 ? shift : 0.0);
    solver::NodeValues<Dim> node;
    node.x = x;
    node.v[0] = floor ? 0.0 : x[Dim - 1];
    if (floor) node.normal[Dim - 1] = -1.0;
    node.p = 9810.0 * (1.0 - x[Dim - 1]);
    node.kind = floor ? solver::NodeKind::rigid_noslip : solver::NodeKind::fluid;
    node.group = floor ? solver::BoundaryGroup::terrain : solver::BoundaryGroup::none;
    node.material = floor ? -1 : (x[0] > 0.5 + shift ? 1 : 0);
    node.h = h;
    node.a[Dim - 1] = -9.81;
    node.p_rate = 0.5 * x[0];
    nodes.push_back(node);
  }
  solver::remesh(mesh, solver::RemeshSettings{});
  return mesh;
}

}  // namespace slidewave::test
