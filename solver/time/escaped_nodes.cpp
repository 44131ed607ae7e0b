#include "solver/time/escaped_nodes.hpp"

#include <algorithm>
#include <cmath>

#include "solver/fem/mesh_topology.hpp"
#include "solver/mesh/geometry.hpp"

namespace slidewave::solver {

template <int Dim>
void resolve_escape_domain(const ParticleMesh<Dim>& mesh, EscapeDomain<Dim>& domain) {
  const auto& nodes = mesh.nodes;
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
    const double side = domain.plan_margin || d == Dim - 1 ? margin : 0.0;
    domain.lower[d] = lower[d] - side;
    domain.upper[d] = upper[d] + side;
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
  }
  if (result.removed == 0) return result;
  // What the mesh loses: every element holding a removed node, whole (header).
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& element = mesh.elements.nodes[e];
    const auto kept = [&](std::int32_t node) { return keep[static_cast<std::size_t>(node)] != 0; };
    if (std::all_of(element.begin(), element.end(), kept)) continue;
    const auto leaving = static_cast<double>(Dim + 1 - std::count_if(element.begin(), element.end(), kept));
    std::array<Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = nodes.x[static_cast<std::size_t>(element[a])];
    const auto material = static_cast<std::size_t>(std::max(mesh.elements.material[e], 0));
    result.volume_per_material[std::min(material, result.volume_per_material.size() - 1)] +=
        std::abs(simplex_measure<Dim>(x)) * (domain.node_share ? leaving / (Dim + 1) : 1.0);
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
  const bool had_faces = mesh.boundary.size() > 0;
  renumber(mesh.elements.nodes, new_index, mesh.elements.material);
  if (mesh.elements.size() == elements_before || !had_faces) {
    renumber(mesh.boundary.nodes, new_index, mesh.boundary.element, mesh.boundary.free_surface);
  } else {
    // Faces point at elements by index, and those moved; the survivors around the hole are
    // free surface now. The next remesh corrects the volume only of a mesh with faces (one
    // it built), and must: without it, the Delaunay rebuild fills the dropped elements again
    // (a mesh without faces, prep's, stays without: its first remesh is not corrected).
    fem::update_boundary_faces(mesh);
  }
  return result;
}

template void resolve_escape_domain<2>(const ParticleMesh<2>&, EscapeDomain<2>&);
template void resolve_escape_domain<3>(const ParticleMesh<3>&, EscapeDomain<3>&);
template EscapeResult remove_escaped_nodes<2>(ParticleMesh<2>&, const EscapeDomain<2>&, std::size_t);
template EscapeResult remove_escaped_nodes<3>(ParticleMesh<3>&, const EscapeDomain<3>&, std::size_t);

}  // namespace slidewave::solver
