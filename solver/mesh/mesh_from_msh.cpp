#include "solver/mesh/mesh_from_msh.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "formats/errors.hpp"
#include "solver/mesh/geometry.hpp"

namespace slidewave::solver {

namespace {

using formats::Diagnostic;
using formats::InputError;

// When a node lies on several rigid groups (a corner between the dam and the terrain, or
// between a slip wall and the floor), the most constraining one wins: no-slip over slip,
// and `basal` first so that the basal friction of the slide sees every node of the failure
// surface.
int rigid_priority(BoundaryGroup group) {
  switch (group) {
    case BoundaryGroup::basal: return 5;
    case BoundaryGroup::dam: return 4;
    case BoundaryGroup::terrain: return 3;
    case BoundaryGroup::wall: return 2;
    case BoundaryGroup::slip: return 1;
    case BoundaryGroup::none: return 0;
  }
  return 0;
}

// Two slip facets of a node whose unit normals are further apart than 45 degrees meet at an
// edge of the walls, not on one curved wall (a meshed cylinder of 16 facets turns by 22.5).
constexpr double kSlipEdgeCosine = 0.7071067811865476;

template <int Dim>
Vec<Dim> point_of(const std::array<double, 3>& x) {
  Vec<Dim> p{};
  for (int d = 0; d < Dim; ++d) p[static_cast<std::size_t>(d)] = x[static_cast<std::size_t>(d)];
  return p;
}

// Unnormalized normal of a boundary facet (edge in 2D, triangle in 3D), with length equal
// to the facet's measure so that averaging weighs facets by their size.
template <int Dim>
Vec<Dim> facet_normal(const std::array<Vec<Dim>, Dim>& p) {
  if constexpr (Dim == 2) {
    return {p[1][1] - p[0][1], -(p[1][0] - p[0][0])};
  } else {
    const Vec<3> a = sub(p[1], p[0]), b = sub(p[2], p[0]);
    return scale(cross(a, b), 0.5);
  }
}

template <typename Array>
Array sorted(Array a) {
  std::sort(a.begin(), a.end());
  return a;
}

constexpr std::int32_t kNone = -1;

[[noreturn]] void fail(const formats::MshFile& msh, const std::string& key, const std::string& message) {
  throw InputError(Diagnostic{msh.path, 0, key, message});
}

// The mesh has the case's dimension, every volume group is a part (a volume left out would
// silently vanish), and every part names a material and a non-empty volume group.
template <int Dim>
void check_parts(const formats::MshFile& msh, const std::vector<PartAssignment>& parts, std::size_t materials) {
  if (msh.dimension() != Dim)
    fail(msh, "", "the mesh has elements of dimension " + std::to_string(msh.dimension()) + " but the case is " +
                      std::to_string(Dim) + "D (geometry.dimension)");
  for (const auto& g : msh.physical_groups) {
    if (g.dim != Dim) continue;
    const bool assigned = std::any_of(parts.begin(), parts.end(), [&](const PartAssignment& p) { return p.group == g.name; });
    if (!assigned) fail(msh, "parts", "physical group '" + g.name + "' of the mesh has no entry in [parts] (which material is it?)");
  }
  for (const auto& part : parts) {
    if (part.material < 0 || static_cast<std::size_t>(part.material) >= materials)
      fail(msh, "parts." + part.group, "material index " + std::to_string(part.material) + " is not in the material table");
    if (!msh.has_group(Dim, part.group))
      fail(msh, "parts." + part.group, "the mesh has no " + std::string(Dim == 3 ? "volume" : "surface") +
                                           " physical group named '" + part.group + "'");
    if (msh.elements_in_group(Dim, part.group).empty())
      fail(msh, "parts." + part.group, "physical group '" + part.group + "' holds no element");
  }
}

// Per msh node: the material and initial velocity of its part, and whether it is in one.
template <int Dim>
struct PartNodes {
  std::vector<std::int32_t> material;
  std::vector<Vec<Dim>> velocity;
  std::vector<char> in_volume;  // node of some element of a part
};

template <int Dim>
PartNodes<Dim> part_nodes(const formats::MshFile& msh, const std::vector<PartAssignment>& parts) {
  const std::size_t n_all = msh.nodes.size();
  PartNodes<Dim> out{std::vector<std::int32_t>(n_all, kNone), std::vector<Vec<Dim>>(n_all, Vec<Dim>{}),
                     std::vector<char>(n_all, 0)};
  const formats::MshElements& volumes = msh.elements_of_dim(Dim);
  for (const auto& part : parts)
    for (const std::size_t e : msh.elements_in_group(Dim, part.group))
      for (int k = 0; k <= Dim; ++k) {
        const auto n = static_cast<std::size_t>(volumes.node(e, k));
        if (out.in_volume[n]) continue;  // on the interface of two parts: the first part listed wins
        out.material[n] = part.material;
        out.velocity[n] = point_of<Dim>(part.initial_velocity);
        out.in_volume[n] = 1;
      }
  return out;
}

// What lies inside each boundary facet, to orient its normal outward: the node of the volume
// element the facet closes (sorted facet nodes -> that node), and the centroid of the part
// nodes for the facets with no element behind them (rigid walls often extend beyond the
// fluid: the tank of a dam break). The sign only matters for reading the normal: free slip
// projects v - (v.n) n, which does not depend on it.
template <int Dim>
struct FacetInsides {
  std::map<std::array<std::int32_t, Dim>, std::int32_t> opposite_node;
  Vec<Dim> fluid_centroid{};

  Vec<Dim> inside(const formats::MshFile& msh, const std::array<std::int32_t, Dim>& facet) const {
    const auto it = opposite_node.find(sorted(facet));
    return it != opposite_node.end() ? point_of<Dim>(msh.nodes[static_cast<std::size_t>(it->second)]) : fluid_centroid;
  }
};

template <int Dim>
FacetInsides<Dim> facet_insides(const formats::MshFile& msh, const std::vector<char>& in_volume) {
  FacetInsides<Dim> out;
  const formats::MshElements& volumes = msh.elements_of_dim(Dim);
  for (std::size_t e = 0; e < volumes.size(); ++e)
    for (int skip = 0; skip <= Dim; ++skip) {
      std::array<std::int32_t, Dim> f{};
      for (int k = 0, j = 0; k <= Dim; ++k)
        if (k != skip) f[static_cast<std::size_t>(j++)] = volumes.node(e, k);
      out.opposite_node.emplace(sorted(f), volumes.node(e, skip));
    }
  std::size_t fluid_count = 0;
  for (std::size_t n = 0; n < msh.nodes.size(); ++n)
    if (in_volume[n]) {
      out.fluid_centroid = add(out.fluid_centroid, point_of<Dim>(msh.nodes[n]));
      ++fluid_count;
    }
  if (fluid_count > 0) out.fluid_centroid = scale(out.fluid_centroid, 1.0 / static_cast<double>(fluid_count));
  return out;
}

// The rigid group of facet f: the most constraining of its physical groups (none if it has
// no rigid one).
BoundaryGroup facet_group(const formats::MshFile& msh, int dim, std::size_t f) {
  BoundaryGroup group = BoundaryGroup::none;
  for (const auto& name : msh.group_names(dim, msh.elements_of_dim(dim).entity_tag[f])) {
    const BoundaryGroup g = boundary_group_from_name(name);
    if (rigid_priority(g) > rigid_priority(group)) group = g;
  }
  return group;
}

// Per msh node, from the rigid facets around it: its group, the sum of their outward normals
// (weighted by their measure), and whether it sits where slip walls meet at an edge; and
// every rigid facet by its corners, for the wall contact (particle_mesh.hpp).
template <int Dim>
struct RigidNodes {
  std::vector<BoundaryGroup> group;
  std::vector<Vec<Dim>> normal;
  // The unit normal of the node's first slip facet, and whether another slip facet of it
  // turns away from that one (an edge or corner where slip walls meet).
  std::vector<Vec<Dim>> first_slip_normal;
  std::vector<char> slip_edge;
  WallFaces<Dim> walls;

  void add_facet(const std::array<std::int32_t, Dim>& ids, BoundaryGroup facet, const Vec<Dim>& nf) {
    for (const auto id : ids) {
      const auto n = static_cast<std::size_t>(id);
      if (rigid_priority(facet) > rigid_priority(group[n])) group[n] = facet;
      normal[n] = add(normal[n], nf);
      if (facet != BoundaryGroup::slip) continue;
      const Vec<Dim> unit = scale(nf, 1.0 / norm(nf));
      if (dot(first_slip_normal[n], first_slip_normal[n]) == 0.0) first_slip_normal[n] = unit;
      else if (dot(unit, first_slip_normal[n]) < kSlipEdgeCosine) slip_edge[n] = 1;
    }
  }
};

template <int Dim>
RigidNodes<Dim> rigid_nodes(const formats::MshFile& msh, const FacetInsides<Dim>& insides) {
  const std::size_t n_all = msh.nodes.size();
  RigidNodes<Dim> out{std::vector<BoundaryGroup>(n_all, BoundaryGroup::none), std::vector<Vec<Dim>>(n_all, Vec<Dim>{}),
                      std::vector<Vec<Dim>>(n_all, Vec<Dim>{}), std::vector<char>(n_all, 0), {}};
  const formats::MshElements& facets = msh.elements_of_dim(Dim - 1);
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const BoundaryGroup group = facet_group(msh, Dim - 1, f);
    if (group == BoundaryGroup::none) continue;
    std::array<std::int32_t, Dim> ids{};
    std::array<Vec<Dim>, Dim> p{};
    Vec<Dim> center{};
    for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) {
      ids[k] = facets.node(f, static_cast<int>(k));
      p[k] = point_of<Dim>(msh.nodes[static_cast<std::size_t>(ids[k])]);
      center = add(center, scale(p[k], 1.0 / Dim));
    }
    out.walls.corners.push_back(p);
    Vec<Dim> nf = facet_normal<Dim>(p);
    if (dot(nf, sub(center, insides.inside(msh, ids))) < 0.0) nf = scale(nf, -1.0);
    out.add_facet(ids, group, nf);
  }
  return out;
}

// The nodes that are fluid or rigid, in file order (deterministic), into mesh.nodes; returns
// each msh node's index there (kNone for the dropped ones).
template <int Dim>
std::vector<std::int32_t> compact_nodes(const formats::MshFile& msh, const PartNodes<Dim>& parts,
                                        const RigidNodes<Dim>& rigid, Nodes<Dim>& nodes) {
  std::vector<std::int32_t> new_index(msh.nodes.size(), kNone);
  for (std::size_t n = 0; n < msh.nodes.size(); ++n) {
    const bool is_rigid = rigid.group[n] != BoundaryGroup::none;
    if (!is_rigid && !parts.in_volume[n]) continue;
    new_index[n] = static_cast<std::int32_t>(nodes.x.size());
    NodeValues<Dim> node;  // a: the scheme sets the initial acceleration (gravity)
    node.x = point_of<Dim>(msh.nodes[n]);
    if (!is_rigid) node.v = parts.velocity[n];  // walls are fixed
    // A slip node where slip walls meet at an edge has no single normal: the averaged one would
    // let the scheme's projection I - n n^T (and the tie to the fluid) slide it into both walls,
    // while its tangent space is the edge's direction only. It holds the fluid, as a node where a
    // slip wall meets a no-slip one does (the wall's priority) and as the lattices of the tests.
    const bool slip = rigid.group[n] == BoundaryGroup::slip && !rigid.slip_edge[n];
    node.kind = !is_rigid ? NodeKind::fluid : slip ? NodeKind::rigid_slip : NodeKind::rigid_noslip;
    node.group = rigid.group[n];
    node.material = is_rigid ? -1 : parts.material[n];
    const double length = norm(rigid.normal[n]);
    if (is_rigid && length > 0.0) node.normal = scale(rigid.normal[n], 1.0 / length);
    nodes.push_back(node);
  }
  return new_index;
}

// The distinct edges, in new node indices, of the msh elements (volumes and rigid facets)
// whose both ends are kept.
std::vector<std::pair<std::int32_t, std::int32_t>> kept_edges(const std::vector<const formats::MshElements*>& sets,
                                                              const std::vector<std::int32_t>& new_index) {
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  for (const formats::MshElements* elements : sets) {
    const int m = elements->nodes_per_element;
    for (std::size_t e = 0; e < elements->size(); ++e)
      for (int a = 0; a < m; ++a)
        for (int b = a + 1; b < m; ++b) {
          const auto i = new_index[static_cast<std::size_t>(elements->node(e, a))];
          const auto j = new_index[static_cast<std::size_t>(elements->node(e, b))];
          if (i >= 0 && j >= 0 && i != j) edges.emplace_back(std::min(i, j), std::max(i, j));
        }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

// Mesh size h: the mean length of the distinct edges of the msh elements that touch the node;
// a node on no edge gets the mean h of the others.
template <int Dim>
void set_mesh_sizes(const formats::MshFile& msh, const std::vector<std::int32_t>& new_index, Nodes<Dim>& nodes) {
  const auto edges = kept_edges({&msh.elements_of_dim(Dim), &msh.elements_of_dim(Dim - 1)}, new_index);
  std::vector<double> length_sum(nodes.size(), 0.0);
  std::vector<int> length_count(nodes.size(), 0);
  for (const auto& [i, j] : edges) {
    const double l = distance(nodes.x[static_cast<std::size_t>(i)], nodes.x[static_cast<std::size_t>(j)]);
    for (const auto k : {i, j}) {
      length_sum[static_cast<std::size_t>(k)] += l;
      ++length_count[static_cast<std::size_t>(k)];
    }
  }
  double total = 0.0;
  std::size_t counted = 0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if (length_count[n] > 0) {
      nodes.h[n] = length_sum[n] / length_count[n];
      total += nodes.h[n];
      ++counted;
    }
  const double mean_h = counted > 0 ? total / static_cast<double>(counted) : 0.0;
  for (auto& h : nodes.h)
    if (h == 0.0) h = mean_h;
}

// The part elements stay as the mesh of step 0, with their part's material and positive
// orientation: the first remesh measures the volume of each material on them and hands
// their materials on (solver/remesh), so that the interface nodes, which belong to one part
// only, do not move a layer of elements from one material to the other.
template <int Dim>
void add_part_elements(const formats::MshFile& msh, const std::vector<PartAssignment>& parts,
                       const std::vector<std::int32_t>& new_index, ParticleMesh<Dim>& mesh) {
  const formats::MshElements& volumes = msh.elements_of_dim(Dim);
  for (const auto& part : parts)
    for (const std::size_t e : msh.elements_in_group(Dim, part.group)) {
      std::array<std::int32_t, Dim + 1> ids{};
      std::array<Vec<Dim>, Dim + 1> p{};
      for (std::size_t k = 0; k <= static_cast<std::size_t>(Dim); ++k) {
        ids[k] = new_index[static_cast<std::size_t>(volumes.node(e, static_cast<int>(k)))];
        p[k] = mesh.nodes.x[static_cast<std::size_t>(ids[k])];
      }
      if (simplex_measure<Dim>(p) < 0.0) std::swap(ids[0], ids[1]);
      mesh.elements.nodes.push_back(ids);
      mesh.elements.material.push_back(part.material);
    }
}

}  // namespace

BoundaryGroup boundary_group_from_name(const std::string& name) {
  if (name == "terrain") return BoundaryGroup::terrain;
  if (name == "basal") return BoundaryGroup::basal;
  if (name == "dam") return BoundaryGroup::dam;
  if (name == "wall") return BoundaryGroup::wall;
  if (name == "slip") return BoundaryGroup::slip;
  return BoundaryGroup::none;
}

template <int Dim>
ParticleMesh<Dim> particle_mesh_from_msh(const formats::MshFile& msh, const std::vector<PartAssignment>& parts,
                                         std::vector<std::string> material_names) {
  check_parts<Dim>(msh, parts, material_names.size());
  const PartNodes<Dim> part = part_nodes<Dim>(msh, parts);
  RigidNodes<Dim> rigid = rigid_nodes<Dim>(msh, facet_insides<Dim>(msh, part.in_volume));
  ParticleMesh<Dim> mesh;
  mesh.material_names = std::move(material_names);
  const auto new_index = compact_nodes<Dim>(msh, part, rigid, mesh.nodes);
  mesh.walls = std::move(rigid.walls);
  set_mesh_sizes<Dim>(msh, new_index, mesh.nodes);
  if (mesh.nodes.size() == 0) fail(msh, "parts", "no node is in a part or on a rigid boundary");
  add_part_elements<Dim>(msh, parts, new_index, mesh);
  return mesh;
}

template ParticleMesh<2> particle_mesh_from_msh<2>(const formats::MshFile&, const std::vector<PartAssignment>&, std::vector<std::string>);
template ParticleMesh<3> particle_mesh_from_msh<3>(const formats::MshFile&, const std::vector<PartAssignment>&, std::vector<std::string>);

}  // namespace slidewave::solver
