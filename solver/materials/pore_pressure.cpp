#include "solver/materials/pore_pressure.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace slidewave::solver {
namespace {

template <int Dim>
double dot(const Vec<Dim>& a, const Vec<Dim>& b) {
  double s = 0.0;
  for (int i = 0; i < Dim; ++i) s += a[i] * b[i];
  return s;
}

// An orthonormal basis of the plane across `up` (the horizontal directions).
template <int Dim>
std::array<Vec<Dim>, Dim - 1> horizontal_basis(const Vec<Dim>& up) {
  std::array<Vec<Dim>, Dim - 1> basis{};
  if constexpr (Dim == 2) {
    basis[0] = {up[1], -up[0]};
  } else {
    // Cross up with the axis it is least aligned with, then complete the triad.
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(up[i]) < std::abs(up[axis])) axis = i;
    Vec<3> e{};
    e[axis] = 1.0;
    Vec<3> a{up[1] * e[2] - up[2] * e[1], up[2] * e[0] - up[0] * e[2], up[0] * e[1] - up[1] * e[0]};
    const double n = std::sqrt(dot<3>(a, a));
    for (double& c : a) c /= n;
    basis[0] = a;
    basis[1] = {up[1] * a[2] - up[2] * a[1], up[2] * a[0] - up[0] * a[2], up[0] * a[1] - up[1] * a[0]};
  }
  return basis;
}

}  // namespace

bool has_pore_fluid(const MaterialTable& table) {
  return std::any_of(table.materials.begin(), table.materials.end(), [](const Material& m) { return m.pore_fluid >= 0; });
}

template <int Dim>
void pore_pressures(const ParticleMesh<Dim>& mesh, const MaterialTable& table, const Vec<Dim>& gravity,
                    PorePressureWorkspace<Dim>& work, std::vector<double>& out) {
  const auto& nodes = mesh.nodes;
  const auto& elements = mesh.elements;
  out.assign(elements.size(), 0.0);
  const double g = std::sqrt(dot<Dim>(gravity, gravity));
  if (!(g > 0.0) || !has_pore_fluid(table)) return;
  const auto n_materials = static_cast<int>(table.materials.size());
  auto pore_fluid_of = [&](int material) {
    return material >= 0 && material < n_materials ? table.materials[static_cast<std::size_t>(material)].pore_fluid : -1;
  };
  auto fluid_material = [&](std::int32_t node) {
    const auto i = static_cast<std::size_t>(node);
    return nodes.kind[i] == NodeKind::fluid ? nodes.material[i] : -1;
  };

  // The slide's interface with its pore fluid: slide nodes of elements holding a fluid node.
  auto& wet = work.wet;
  wet.assign(nodes.size(), 0);
  for (const auto& element : elements.nodes)
    for (auto a : element) {
      const int fluid = pore_fluid_of(fluid_material(a));
      if (fluid < 0) continue;
      for (auto b : element)
        if (fluid_material(b) == fluid) wet[static_cast<std::size_t>(a)] = 1;
    }
  double cell = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (wet[i]) cell = std::max(cell, nodes.h[i]);
  if (!(cell > 0.0)) return;  // no wet slide node (or no spacing): dry everywhere

  Vec<Dim> up;
  for (int i = 0; i < Dim; ++i) up[i] = -gravity[i] / g;
  const auto across = horizontal_basis<Dim>(up);
  using Key = typename PorePressureWorkspace<Dim>::Cell;
  auto key_of = [&](const std::array<double, Dim - 1>& q) {
    Key k;
    for (int d = 0; d < Dim - 1; ++d) k[d] = static_cast<long>(std::floor(q[d] / cell));
    return k;
  };
  auto horizontal = [&](const Vec<Dim>& x) {
    std::array<double, Dim - 1> q;
    for (int d = 0; d < Dim - 1; ++d) q[d] = dot<Dim>(x, across[d]);
    return q;
  };
  auto& columns = work.columns;
  columns.clear();
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (wet[i]) columns.emplace_back(key_of(horizontal(nodes.x[i])), static_cast<std::int32_t>(i));
  std::sort(columns.begin(), columns.end());
  const auto cell_less = [](const auto& entry, const Key& key) { return entry.first < key; };

  for (std::size_t e = 0; e < elements.size(); ++e) {
    const int material = elements.material[e];
    const int fluid = pore_fluid_of(material);
    if (fluid < 0) continue;
    Vec<Dim> c{};
    for (auto a : elements.nodes[e])
      for (int i = 0; i < Dim; ++i) c[i] += nodes.x[static_cast<std::size_t>(a)][i] / (Dim + 1);
    const double z_c = dot<Dim>(c, up);
    const auto q_c = horizontal(c);
    const Key k_c = key_of(q_c);
    int best = -1;
    double z_best = 0.0;
    Key k = k_c;
    auto visit = [&] {
      for (auto it = std::lower_bound(columns.begin(), columns.end(), k, cell_less);
           it != columns.end() && it->first == k; ++it) {
        const auto node = it->second;
        const auto i = static_cast<std::size_t>(node);
        if (nodes.material[i] != material) continue;
        const auto q = horizontal(nodes.x[i]);
        double d2 = 0.0;
        for (int d = 0; d < Dim - 1; ++d) d2 += (q[d] - q_c[d]) * (q[d] - q_c[d]);
        const double z = dot<Dim>(nodes.x[i], up);
        if (d2 >= nodes.h[i] * nodes.h[i] || z < z_c) continue;
        if (best < 0 || z > z_best) best = node, z_best = z;
      }
    };
    if constexpr (Dim == 2) {
      for (long di = -1; di <= 1; ++di) k[0] = k_c[0] + di, visit();
    } else {
      for (long di = -1; di <= 1; ++di)
        for (long dj = -1; dj <= 1; ++dj) k[0] = k_c[0] + di, k[1] = k_c[1] + dj, visit();
    }
    if (best < 0) continue;
    const double rho_f = table.materials[static_cast<std::size_t>(fluid)].density;
    out[e] = nodes.p[static_cast<std::size_t>(best)] + rho_f * g * (z_best - z_c);
  }
}

template void pore_pressures<2>(const ParticleMesh<2>&, const MaterialTable&, const Vec<2>&, PorePressureWorkspace<2>&,
                                 std::vector<double>&);
template void pore_pressures<3>(const ParticleMesh<3>&, const MaterialTable&, const Vec<3>&, PorePressureWorkspace<3>&,
                                 std::vector<double>&);

}  // namespace slidewave::solver
