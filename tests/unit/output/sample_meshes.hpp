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
    solver::Vec<Dim> v{};
    v[0] = floor ? 0.0 : x[Dim - 1];
    nodes.x.push_back(x);
    nodes.x_old.push_back(x);
    nodes.v.push_back(v);
    nodes.v_old.push_back(v);
    solver::Vec<Dim> normal{};
    if (floor) normal[Dim - 1] = -1.0;
    nodes.normal.push_back(normal);
    nodes.p.push_back(9810.0 * (1.0 - x[Dim - 1]));
    nodes.p_old.push_back(nodes.p.back());
    nodes.kind.push_back(floor ? solver::NodeKind::rigid_noslip : solver::NodeKind::fluid);
    nodes.group.push_back(floor ? solver::BoundaryGroup::terrain : solver::BoundaryGroup::none);
    nodes.material.push_back(floor ? -1 : (x[0] > 0.5 + shift ? 1 : 0));
    nodes.free_surface.push_back(0);
    nodes.isolated.push_back(0);
    nodes.h.push_back(h);
    solver::Vec<Dim> a{};
    a[Dim - 1] = -9.81;
    nodes.a.push_back(a);
    nodes.p_rate.push_back(0.5 * x[0]);
  }
  solver::remesh(mesh, solver::RemeshSettings{});
  return mesh;
}

}  // namespace slidewave::test
