#include "solver/time/escaped_nodes.hpp"

#include <algorithm>
#include <cmath>

#include "solver/mesh/geometry.hpp"

namespace slidewave::solver {

template <int Dim>
double lattice_node_volume_factor() {
  if constexpr (Dim == 2) return std::sqrt(3.0) / 2.0;
  else return 1.0 / std::sqrt(2.0);
}

template <int Dim>
void resolve_escape_domain(const ParticleMesh<Dim>& mesh, double fluid_element_volume, EscapeDomain<Dim>& domain) {
  const auto& nodes = mesh.nodes;
  if (!(domain.node_volume_factor > 0.0)) {
    double sum = 0.0;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes.kind[i] == NodeKind::fluid) sum += std::pow(nodes.h[i], Dim);
    domain.node_volume_factor =
        fluid_element_volume > 0.0 && sum > 0.0 ? fluid_element_volume / sum : lattice_node_volume_factor<Dim>();
  }
  if (domain.has_box() || !domain.enabled) return;
  Vec<Dim> lower, upper;
  lower.fill(HUGE_VAL);
  upper.fill(-HUGE_VAL);
  double h_max = 0.0;
  bool any = false;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.kind[i] == NodeKind::fluid) continue;
    any = true;
    for (int d = 0; d < Dim; ++d) {
      lower[d] = std::min(lower[d], nodes.x[i][d]);
      upper[d] = std::max(upper[d], nodes.x[i][d]);
    }
    h_max = std::max(h_max, nodes.h[i]);
  }
  if (!any) {  // nothing holds the fluid: no box can be told, nothing escapes
    domain.enabled = false;
    return;
  }
  const double margin = domain.margin > 0.0 ? domain.margin : 3.0 * h_max;
  for (int d = 0; d < Dim; ++d) {
    domain.lower[d] = lower[d] - margin;
    domain.upper[d] = upper[d] + margin;
  }
}

namespace {

template <typename T>
void compact(std::vector<T>& field, const std::vector<char>& keep) {
  if (field.size() != keep.size()) return;  // an array the caller does not use (empty)
  std::size_t w = 0;
  for (std::size_t r = 0; r < field.size(); ++r)
    if (keep[r]) field[w++] = field[r];
  field.resize(w);
}

// Keeps the rows whose nodes all survive, renumbered; `extra` are parallel arrays.
template <std::size_t N, typename... Extra>
void renumber(std::vector<std::array<std::int32_t, N>>& rows, const std::vector<std::int32_t>& new_index,
              Extra&... extra) {
  std::vector<char> keep(rows.size(), 1);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (auto& node : rows[r]) {
      node = new_index[static_cast<std::size_t>(node)];
      if (node < 0) keep[r] = 0;
    }
  compact(rows, keep);
  (compact(extra, keep), ...);
}

}  // namespace

template <int Dim>
EscapeResult remove_escaped_nodes(ParticleMesh<Dim>& mesh, const EscapeDomain<Dim>& domain, std::size_t material_count) {
  EscapeResult result;
  result.volume_per_material.assign(std::max<std::size_t>(material_count, 1), 0.0);
  if (!domain.enabled) return result;
  auto& nodes = mesh.nodes;
  const std::size_t n = nodes.size();
  std::vector<char> keep(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes.kind[i] != NodeKind::fluid) continue;
    bool outside = false;
    for (int d = 0; d < Dim; ++d)
      outside = outside || !(nodes.x[i][d] >= domain.lower[d] && nodes.x[i][d] <= domain.upper[d]);
    if (!outside && domain.below_ground) outside = domain.below_ground(nodes.x[i]);
    if (!outside) continue;
    keep[i] = 0;
    ++result.removed;
    const auto material = static_cast<std::size_t>(std::max(nodes.material[i], 0));
    result.volume_per_material[std::min(material, result.volume_per_material.size() - 1)] +=
        domain.node_volume_factor * std::pow(nodes.h[i], Dim);
  }
  if (result.removed == 0) return result;
  // Nodes in elements: their lumped share replaces the c h^Dim estimate (header).
  std::vector<double> lumped(n, 0.0);
  for (const auto& element : mesh.elements.nodes) {
    bool touches = false;
    for (auto node : element) touches = touches || !keep[static_cast<std::size_t>(node)];
    if (!touches) continue;
    std::array<Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = nodes.x[static_cast<std::size_t>(element[a])];
    const double share = std::abs(simplex_measure<Dim>(x)) / (Dim + 1);
    for (auto node : element) lumped[static_cast<std::size_t>(node)] += share;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i] || !(lumped[i] > 0.0)) continue;
    const auto material = std::min(static_cast<std::size_t>(std::max(nodes.material[i], 0)), result.volume_per_material.size() - 1);
    result.volume_per_material[material] += lumped[i] - domain.node_volume_factor * std::pow(nodes.h[i], Dim);
  }

  std::vector<std::int32_t> new_index(n, -1);
  std::int32_t next = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) new_index[i] = next++;
  compact(nodes.x, keep);
  compact(nodes.v, keep);
  compact(nodes.v_old, keep);
  compact(nodes.x_old, keep);
  compact(nodes.normal, keep);
  compact(nodes.p, keep);
  compact(nodes.p_old, keep);
  compact(nodes.kind, keep);
  compact(nodes.group, keep);
  compact(nodes.material, keep);
  compact(nodes.free_surface, keep);
  compact(nodes.isolated, keep);
  compact(nodes.h, keep);
  compact(nodes.a, keep);
  compact(nodes.p_rate, keep);
  const std::size_t elements_before = mesh.elements.size();
  renumber(mesh.elements.nodes, new_index, mesh.elements.material);
  if (mesh.elements.size() == elements_before) {
    renumber(mesh.boundary.nodes, new_index, mesh.boundary.element, mesh.boundary.free_surface);
  } else {
    // Faces point at elements by index, and those moved: the caller rebuilds the faces
    // (the remesher or fem::update_boundary_faces).
    mesh.boundary = BoundaryFaces<Dim>{};
  }
  return result;
}

template double lattice_node_volume_factor<2>();
template double lattice_node_volume_factor<3>();
template void resolve_escape_domain<2>(const ParticleMesh<2>&, double, EscapeDomain<2>&);
template void resolve_escape_domain<3>(const ParticleMesh<3>&, double, EscapeDomain<3>&);
template EscapeResult remove_escaped_nodes<2>(ParticleMesh<2>&, const EscapeDomain<2>&, std::size_t);
template EscapeResult remove_escaped_nodes<3>(ParticleMesh<3>&, const EscapeDomain<3>&, std::size_t);

}  // namespace slidewave::solver
