// A layer of material on a rigid bed, for the tests of the yield-stress laws in the scheme.
//
// The bed is the x axis and gravity is tilted by the slope angle theta,
// g = |g| (sin theta, -cos theta): the same physics as a layer on an inclined plane, in a
// frame where the structured mesh is aligned with the bed. The layer [0, length] x
// [0, thickness] is a grid of spacing ~h split into triangles (alternating diagonals); the
// bottom row of nodes is the rigid no-slip bed, tagged with `bed_group` (basal: the basal
// friction angle applies to the first row of elements). All other faces are free.
#pragma once

#include "solver/materials/material.hpp"
#include "solver/mesh/particle_mesh.hpp"
#include "solver/time/pfem_simulation.hpp"

#include <cmath>
#include <numbers>

namespace slidewave::solver::testing {

struct LayerSpec {
  double length = 1.0;
  double thickness = 0.1;
  double spacing = 0.01;
  BoundaryGroup bed_group = BoundaryGroup::basal;
};

struct Layer {
  ParticleMesh<2> mesh;
  int nx = 0, ny = 0;  // cells along and across
  int node(int i, int j) const { return j * (nx + 1) + i; }
};

inline Layer make_layer(const LayerSpec& spec) {
  Layer layer;
  layer.nx = static_cast<int>(std::lround(spec.length / spec.spacing));
  layer.ny = static_cast<int>(std::lround(spec.thickness / spec.spacing));
  const double hx = spec.length / layer.nx, hy = spec.thickness / layer.ny;
  auto& n = layer.mesh.nodes;
  for (int j = 0; j <= layer.ny; ++j)
    for (int i = 0; i <= layer.nx; ++i) {
      const bool bed = j == 0;
      n.x.push_back({i * hx, j * hy});
      n.v.push_back({0.0, 0.0});
      n.p.push_back(0.0);
      n.normal.push_back(bed ? Vec<2>{0.0, -1.0} : Vec<2>{0.0, 0.0});
      n.kind.push_back(bed ? NodeKind::rigid_noslip : NodeKind::fluid);
      n.group.push_back(bed ? spec.bed_group : BoundaryGroup::none);
      n.material.push_back(bed ? -1 : 0);
      n.h.push_back(std::min(hx, hy));
    }
  for (int j = 0; j < layer.ny; ++j)
    for (int i = 0; i < layer.nx; ++i) {
      const int a = layer.node(i, j), b = layer.node(i + 1, j), c = layer.node(i + 1, j + 1), d = layer.node(i, j + 1);
      if ((i + j) % 2 == 0) {
        layer.mesh.elements.nodes.push_back({a, b, c});
        layer.mesh.elements.nodes.push_back({a, c, d});
      } else {
        layer.mesh.elements.nodes.push_back({a, b, d});
        layer.mesh.elements.nodes.push_back({b, c, d});
      }
      layer.mesh.elements.material.push_back(0);
      layer.mesh.elements.material.push_back(0);
    }
  layer.mesh.material_names = {"layer"};
  return layer;
}

inline Vec<2> tilted_gravity(double slope_degrees, double g = 9.81) {
  const double theta = slope_degrees * std::numbers::pi / 180.0;
  return {g * std::sin(theta), -g * std::cos(theta)};
}

// The lithostatic pressure of an infinite layer, rho g cos(theta) (H - y): the state of a
// layer at rest on a slope (its yield stress is built from it from the first iteration on).
inline void set_lithostatic_pressure(ParticleMesh<2>& mesh, double density, const Vec<2>& gravity, double thickness) {
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    mesh.nodes.p[i] = density * (-gravity[1]) * (thickness - mesh.nodes.x[i][1]);
}

// Scheme settings for yield-stress materials: direct momentum solver (mu_bar spans many
// decades, see materials/material.hpp).
inline SchemeSettings<2> yield_scheme(const Vec<2>& gravity) {
  SchemeSettings<2> scheme;
  scheme.gravity = gravity;
  scheme.momentum_solver.kind = linalg::SolverKind::cholmod;
  scheme.max_iterations = 30;
  // 1e-3: the Picard iteration on mu_bar gains little below it, and the acceptance of these
  // tests is 10% on velocities.
  scheme.velocity_tolerance = 1.0e-3;
  scheme.pressure_tolerance = 1.0e-3;
  return scheme;
}

}  // namespace slidewave::solver::testing
