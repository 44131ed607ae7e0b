// PFEM-like point clouds for the remesh benchmarks: a block of water nodes (a jittered
// cubic lattice, as nodes are after some flow) on a rigid floor and between rigid walls
// (regular lattices, as prep meshes them), about `target` nodes in all.
#pragma once

#include <cmath>
#include <random>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::bench {

inline solver::ParticleMesh<3> water_block(std::size_t target, unsigned seed = 1) {
  solver::ParticleMesh<3> mesh;
  mesh.material_names = {"water"};
  const int n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(target))));
  const double h = 1.0 / n;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  auto& nodes = mesh.nodes;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const bool floor = k == 0, wall = i == 0 || j == 0 || i == n - 1 || j == n - 1;
        const bool rigid = floor || wall;
        solver::Vec<3> x{i * h, j * h, k * h};
        if (!rigid)
          for (auto& c : x) c += jitter(random);
        solver::Vec<3> normal{};
        if (floor) normal = {0, 0, -1};
        else if (i == 0) normal = {-1, 0, 0};
        else if (i == n - 1) normal = {1, 0, 0};
        else if (j == 0) normal = {0, -1, 0};
        else if (j == n - 1) normal = {0, 1, 0};
        solver::NodeValues<3> node;
        node.x = x;
        node.normal = normal;
        node.kind = rigid ? solver::NodeKind::rigid_noslip : solver::NodeKind::fluid;
        node.group = rigid ? solver::BoundaryGroup::wall : solver::BoundaryGroup::none;
        node.material = rigid ? -1 : 0;
        node.h = h;
        nodes.push_back(node);
      }
  return mesh;
}

}  // namespace slidewave::bench
