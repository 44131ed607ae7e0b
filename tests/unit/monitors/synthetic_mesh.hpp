// Synthetic PFEM meshes for the monitor tests: a box of fluid nodes split into simplices
// (triangles in 2D, the six Kuhn tetrahedra of each cube in 3D, which conform across
// cubes), all of one material, that tests then move with a known velocity field.
#pragma once

#include <array>
#include <functional>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver::monitors::testing {

// Box [lo, hi] with n cells per axis, all nodes and elements of `material`.
template <int Dim>
ParticleMesh<Dim> box_mesh(const Vec<Dim>& lo, const Vec<Dim>& hi, const std::array<int, Dim>& n, int material) {
  ParticleMesh<Dim> mesh;
  std::array<int, Dim> stride;
  int count = 1;
  for (int k = 0; k < Dim; ++k) { stride[k] = count; count *= n[k] + 1; }
  auto& nodes = mesh.nodes;
  for (int id = 0; id < count; ++id) {
    Vec<Dim> x;
    for (int k = 0; k < Dim; ++k) {
      const int ik = (id / stride[k]) % (n[k] + 1);
      x[k] = lo[k] + (hi[k] - lo[k]) * ik / n[k];
    }
    NodeValues<Dim> node;
    node.x = x;
    node.material = material;
    node.h = (hi[0] - lo[0]) / n[0];
    nodes.push_back(node);
  }
  auto add = [&](const std::array<std::int32_t, Dim + 1>& e) {
    mesh.elements.nodes.push_back(e);
    mesh.elements.material.push_back(material);
  };
  if constexpr (Dim == 2) {
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int a = i + j * stride[1];
        add({a, a + 1, a + 1 + stride[1]});
        add({a, a + 1 + stride[1], a + stride[1]});
      }
  } else {
    static constexpr int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const int base = i * stride[0] + j * stride[1] + k * stride[2];
          for (const auto& p : perms) {
            std::array<std::int32_t, 4> e;
            int v = base;
            e[0] = v;
            for (int s = 0; s < 3; ++s) { v += stride[p[s]]; e[s + 1] = v; }
            add(e);
          }
        }
  }
  return mesh;
}

// Appends `other` (nodes and elements) to `mesh`.
template <int Dim>
void append(ParticleMesh<Dim>& mesh, const ParticleMesh<Dim>& other) {
  const auto offset = static_cast<std::int32_t>(mesh.nodes.size());
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(mesh.nodes.x, other.nodes.x); cat(mesh.nodes.x_old, other.nodes.x_old);
  cat(mesh.nodes.v, other.nodes.v); cat(mesh.nodes.v_old, other.nodes.v_old);
  cat(mesh.nodes.normal, other.nodes.normal); cat(mesh.nodes.p, other.nodes.p);
  cat(mesh.nodes.p_old, other.nodes.p_old); cat(mesh.nodes.kind, other.nodes.kind);
  cat(mesh.nodes.group, other.nodes.group); cat(mesh.nodes.material, other.nodes.material);
  cat(mesh.nodes.free_surface, other.nodes.free_surface); cat(mesh.nodes.isolated, other.nodes.isolated);
  cat(mesh.nodes.h, other.nodes.h);
  for (auto e : other.elements.nodes) {
    for (auto& id : e) id += offset;
    mesh.elements.nodes.push_back(e);
  }
  cat(mesh.elements.material, other.elements.material);
}

// Sets every node's velocity from `field` and moves it by v dt (explicit Euler: exact for
// fields that do not change along the trajectories, like the ones the tests use).
template <int Dim>
void advance(ParticleMesh<Dim>& mesh, const std::function<Vec<Dim>(const Vec<Dim>&)>& field, double dt) {
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    mesh.nodes.v[i] = field(mesh.nodes.x[i]);
    for (int k = 0; k < Dim; ++k) mesh.nodes.x[i][k] += dt * mesh.nodes.v[i][k];
  }
}

template <int Dim>
void set_velocity(ParticleMesh<Dim>& mesh, const std::function<Vec<Dim>(const Vec<Dim>&)>& field) {
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) mesh.nodes.v[i] = field(mesh.nodes.x[i]);
}

}  // namespace slidewave::solver::monitors::testing
