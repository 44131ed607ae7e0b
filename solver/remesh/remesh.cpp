#include "solver/remesh/remesh.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "solver/mesh/geometry.hpp"
#include "solver/mesh/thread_blocks.hpp"
#include "solver/mesh/wall_contact.hpp"

namespace slidewave::solver {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::int32_t no_index = -1;

// Vertex info: node index. Cell info: element index in the kept mesh, or -1 when dropped.
template <int Dim>
struct Cgal;

template <>
struct Cgal<2> {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, Kernel>;
  using Fb = CGAL::Triangulation_face_base_with_info_2<std::int32_t, Kernel>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using Triangulation = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
  using Point = Kernel::Point_2;
  using Cell = Triangulation::Face_handle;
  using Vertex = Triangulation::Vertex_handle;
  static Point point(const Vec<2>& x) { return {x[0], x[1]}; }
  static auto cells(const Triangulation& t) { return t.finite_face_handles(); }
  static std::size_t cell_count(const Triangulation& t) { return t.number_of_faces(); }
  static Cell incident_cell(const Vertex& v) { return v->face(); }
  template <typename F>
  static void for_each_edge(const Triangulation& t, F&& f) {
    for (const auto& e : t.finite_edges())
      f(e.first->vertex(Triangulation::cw(e.second))->info(), e.first->vertex(Triangulation::ccw(e.second))->info());
  }
};

template <>
struct Cgal<3> {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::int32_t, Kernel>;
  using Cb = CGAL::Triangulation_cell_base_with_info_3<std::int32_t, Kernel, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Sequential_tag>;
  using Triangulation = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
  using Point = Kernel::Point_3;
  using Cell = Triangulation::Cell_handle;
  using Vertex = Triangulation::Vertex_handle;
  static Point point(const Vec<3>& x) { return {x[0], x[1], x[2]}; }
  static auto cells(const Triangulation& t) { return t.finite_cell_handles(); }
  static std::size_t cell_count(const Triangulation& t) { return t.number_of_finite_cells(); }
  static Cell incident_cell(const Vertex& v) { return v->cell(); }
  template <typename F>
  static void for_each_edge(const Triangulation& t, F&& f) {
    for (const auto& e : t.finite_edges()) f(e.first->vertex(e.second)->info(), e.first->vertex(e.third)->info());
  }
};

template <int Dim>
using Triangulation = typename Cgal<Dim>::Triangulation;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <int Dim>
void build(Triangulation<Dim>& t, const Nodes<Dim>& nodes) {
  std::vector<std::pair<typename Cgal<Dim>::Point, std::int32_t>> points;
  points.reserve(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) points.emplace_back(Cgal<Dim>::point(nodes.x[i]), static_cast<std::int32_t>(i));
  // The range insertion sorts the points along a Hilbert curve first (spatial sort), which
  // makes point location walk a short way from the previous vertex: O(n log n) overall.
  t.insert(points.begin(), points.end());
}

template <int Dim>
std::array<std::int32_t, Dim + 1> cell_nodes(const typename Cgal<Dim>::Cell& c) {
  std::array<std::int32_t, Dim + 1> ids{};
  for (int k = 0; k <= Dim; ++k) ids[static_cast<std::size_t>(k)] = c->vertex(k)->info();
  return ids;
}

template <int Dim>
std::array<Vec<Dim>, Dim + 1> positions(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids) {
  std::array<Vec<Dim>, Dim + 1> p{};
  for (int k = 0; k <= Dim; ++k) p[static_cast<std::size_t>(k)] = nodes.x[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])];
  return p;
}

bool is_rigid(NodeKind kind) { return kind != NodeKind::fluid; }

// Measure of the regular simplex of edge h: sqrt(3)/4 h^2 (triangle), h^3 / (6 sqrt 2) (tet).
template <int Dim>
double regular_simplex_measure(double h) {
  if constexpr (Dim == 2) return std::numbers::sqrt3 / 4.0 * h * h;
  else return h * h * h / (6.0 * std::numbers::sqrt2);
}

template <int Dim>
double mean_h(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids) {
  double s = 0.0;
  for (const auto i : ids) s += nodes.h[static_cast<std::size_t>(i)];
  return s / (Dim + 1);
}

template <int Dim>
Vec<Dim> centroid(const std::array<Vec<Dim>, Dim + 1>& p) {
  Vec<Dim> c{};
  for (const auto& x : p) c = add(c, scale(x, 1.0 / (Dim + 1)));
  return c;
}

// Whether a simplex of rigid nodes lies on the fluid side of the walls its nodes are on:
// its centroid is behind every node's outward normal. A node without a normal (a wall
// made of loose nodes) answers no.
template <int Dim>
bool inside_walls(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids, const std::array<Vec<Dim>, Dim + 1>& p) {
  const Vec<Dim> c = centroid<Dim>(p);
  for (int k = 0; k <= Dim; ++k) {
    const auto& n = nodes.normal[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])];
    if (dot(n, n) == 0.0 || dot(sub(c, p[static_cast<std::size_t>(k)]), n) >= 0.0) return false;
  }
  return true;
}

// Whether point c lies in the simplex p (barycentric coordinates >= -tolerance).
template <int Dim>
bool contains(const std::array<Vec<Dim>, Dim + 1>& p, const Vec<Dim>& c) {
  const double whole = simplex_measure<Dim>(p);
  if (whole == 0.0) return false;
  for (int k = 0; k <= Dim; ++k) {
    auto q = p;
    q[static_cast<std::size_t>(k)] = c;
    if (simplex_measure<Dim>(q) / whole < -1e-12) return false;
  }
  return true;
}

// The domain of the previous mesh with its nodes where the step moved them, by the previous
// node numbers (ParticleMesh::previous_node), for the new wall cells' test (remesh.hpp,
// "Walls"). Empty without a previous mesh the remesher built (boundary faces).
template <int Dim>
class PreviousDomain {
 public:
  PreviousDomain() = default;
  explicit PreviousDomain(const ParticleMesh<Dim>& mesh) {
    const std::size_t n = mesh.nodes.size();
    if (mesh.boundary.size() == 0) return;
    for (const auto& element : mesh.elements.nodes)
      for (const auto i : element)
        if (i < 0 || static_cast<std::size_t>(i) >= n) return;  // not this cloud's mesh
    start_.assign(n + 1, 0);
    simplex_.reserve(mesh.elements.size());
    for (const auto& element : mesh.elements.nodes) {
      simplex_.push_back(positions(mesh.nodes, element));
      for (const auto i : element) ++start_[static_cast<std::size_t>(i) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
    around_.resize(start_[n]);
    auto fill = start_;
    for (std::size_t e = 0; e < mesh.elements.size(); ++e)
      for (const auto i : mesh.elements.nodes[e]) around_[fill[static_cast<std::size_t>(i)]++] = static_cast<std::int32_t>(e);
  }
  bool known() const { return !simplex_.empty(); }
  // Whether point c lies in a previous element around the previous node `node` (-1: none).
  bool covers(std::int32_t node, const Vec<Dim>& c) const {
    const auto i = static_cast<std::size_t>(node);
    if (node < 0 || i + 1 >= start_.size()) return false;
    for (std::size_t k = start_[i]; k < start_[i + 1]; ++k)
      if (contains<Dim>(simplex_[static_cast<std::size_t>(around_[k])], c)) return true;
    return false;
  }

 private:
  std::vector<std::array<Vec<Dim>, Dim + 1>> simplex_;  // the previous elements, at the moved nodes
  std::vector<std::size_t> start_;                     // previous node -> its elements (compressed rows)
  std::vector<std::int32_t> around_;
};

// Whether one of a cell's fluid nodes lies closer to its rigid node `wall` than `reach_in_h`
// times that node's h: the flow has reached the wall there (the contact test of both rules
// below, bridges_to_walls and spans_air_to_dry_wall).
template <int Dim>
bool fluid_touches(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids, std::size_t wall, double reach_in_h) {
  const double reach = reach_in_h * nodes.h[wall];
  for (const auto fluid : ids) {
    const auto f = static_cast<std::size_t>(fluid);
    if (is_rigid(nodes.kind[f])) continue;
    const auto d = sub(nodes.x[f], nodes.x[wall]);
    if (dot(d, d) < reach * reach) return true;
  }
  return false;
}

// A cell joining fluid nodes to rigid nodes that the previous mesh did not cover (its
// centroid in none of the previous elements around its nodes) and whose fluid nodes do not
// touch its rigid nodes (none closer than `touch` times the rigid node's h): the alpha shape
// bridging the water's surface to the wall nodes ahead of or above it, volume that the
// step's mesh did not hold (remesh.hpp, "Walls"). A reconnection inside the previous domain
// passes, and so does a flow that reaches a wall.
template <int Dim>
bool bridges_to_walls(const Nodes<Dim>& nodes, const PreviousDomain<Dim>& domain, const std::vector<std::int32_t>& origin,
                      const std::array<std::int32_t, Dim + 1>& ids, const std::array<Vec<Dim>, Dim + 1>& p, double touch) {
  if (!domain.known() || std::none_of(ids.begin(), ids.end(), [&](std::int32_t i) { return is_rigid(nodes.kind[static_cast<std::size_t>(i)]); }))
    return false;
  const Vec<Dim> c = centroid<Dim>(p);
  for (const auto i : ids)
    if (static_cast<std::size_t>(i) < origin.size() && domain.covers(origin[static_cast<std::size_t>(i)], c)) return false;
  for (const auto wall : ids) {
    const auto w = static_cast<std::size_t>(wall);
    if (!is_rigid(nodes.kind[w])) continue;
    if (fluid_touches(nodes, ids, w, touch)) return false;  // contact
  }
  return true;
}

// Which rigid nodes are wet: those in an element of the previous mesh (see remesh.hpp,
// "Wetting"). Without a previous mesh (a first build from nodes only) every wall counts as wet.
class WetWalls {
 public:
  WetWalls() = default;
  explicit WetWalls(std::vector<char> wet) : wet_(std::move(wet)), known_(true) {}
  bool all_wet() const { return !known_; }
  bool wet(std::int32_t node) const { return !known_ || wet_[static_cast<std::size_t>(node)] != 0; }
  // After a renumbering of the nodes (old -> new, -1: removed); new nodes are fluid (dry).
  void renumber(const std::vector<std::int32_t>& new_index, std::size_t new_size) {
    if (!known_ || new_index.empty()) return;
    std::vector<char> moved(new_size, 0);
    for (std::size_t i = 0; i < new_index.size(); ++i)
      if (new_index[i] >= 0) moved[static_cast<std::size_t>(new_index[i])] = wet_[i];
    wet_ = std::move(moved);
  }

 private:
  std::vector<char> wet_;
  bool known_ = false;
};

template <int Dim>
WetWalls wet_walls(const ParticleMesh<Dim>& mesh) {
  const std::size_t n = mesh.nodes.size();
  if (mesh.elements.size() == 0) return {};
  std::vector<char> wet(n, 0);
  for (const auto& element : mesh.elements.nodes)
    for (const auto i : element) {
      if (i < 0 || static_cast<std::size_t>(i) >= n) return {};  // not this cloud's mesh
      wet[static_cast<std::size_t>(i)] = 1;
    }
  return WetWalls(std::move(wet));
}

// A cell joining fluid nodes to a dry rigid node spans the air between a free surface and a
// wall (the terrain above a lake's shore, a dam's face above the water) unless one of its
// fluid nodes touches one of its dry rigid nodes: closer than contact_distance times that
// node's h. Kept, such cells would be water: the lake's free surface would climb to the
// wall nodes above it, a surface out of level that sets the lake at rest moving.
template <int Dim>
bool spans_air_to_dry_wall(const Nodes<Dim>& nodes, const WetWalls& wet, const std::array<std::int32_t, Dim + 1>& ids,
                           double contact_distance) {
  if (wet.all_wet()) return false;
  bool dry = false;
  for (const auto wall : ids) {
    const auto w = static_cast<std::size_t>(wall);
    if (!is_rigid(nodes.kind[w]) || wet.wet(wall)) continue;
    dry = true;
    if (fluid_touches(nodes, ids, w, contact_distance)) return false;  // contact
  }
  return dry;
}

// A cell joining fluid nodes to wet wall nodes that fails the alpha test by its shape, not
// its size: no edge longer than that of the regular simplex the alpha test admits. Between
// a wall of coarse or uneven nodes and the fluid on it such flat cells are the contact, not
// a gap: dropped, they open a free surface on the wall under water, where the pressure is
// then held at zero and the water drains into the hole (measured on the Vajont demo: five
// cells at the dam's foot at the first remesh, water falling there at 10 m/s after 1 s).
template <int Dim>
bool wall_contact_sliver(const Nodes<Dim>& nodes, const WetWalls& wet, const std::array<std::int32_t, Dim + 1>& ids,
                         const std::array<Vec<Dim>, Dim + 1>& p, double alpha) {
  if (wet.all_wet()) return false;  // no previous mesh: nothing says the walls are in contact
  bool wall = false;
  for (const auto i : ids) {
    if (!is_rigid(nodes.kind[static_cast<std::size_t>(i)])) continue;
    if (!wet.wet(i)) return false;
    wall = true;
  }
  if (!wall) return false;
  // Regular simplex of circumradius R: edge R sqrt(3) (triangle), R 4/sqrt(6) (tetrahedron).
  const double edge_per_radius = Dim == 2 ? std::sqrt(3.0) : 4.0 / std::sqrt(6.0);
  const double longest_allowed = edge_per_radius * alpha * mean_h(nodes, ids);
  for (int a = 0; a <= Dim; ++a)
    for (int b = a + 1; b <= Dim; ++b)
      if (distance(p[static_cast<std::size_t>(a)], p[static_cast<std::size_t>(b)]) > longest_allowed) return false;
  return simplex_measure<Dim>(p) != 0.0;
}

// Cell status during filtering, in the cell info; then the element index (or no_index).
constexpr std::int32_t status_fluid = 0;          // kept: has a fluid node, passes alpha
constexpr std::int32_t status_wall_wedge = -2;    // rigid-only, inside the walls, passes alpha
constexpr std::int32_t status_wedge_kept = -3;    // minus the layer: such a wedge reached from fluid cells
constexpr int wedge_layers = 3;  // enough for a 4-element-wide box (measured: 2 layers leave 0.2% dry)

bool kept_status(std::int32_t status) { return status == status_fluid || status < status_wedge_kept; }

// Flat slivers on the boundary of the kept cells are dropped (remesh.hpp, "Slivers"): a kept
// sliver with two or more faces on the boundary (towards a dropped or infinite cell) has all
// four nodes on those faces, so without it the boundary runs through the same nodes, over
// its other faces, and no node changes between interior and boundary; the volume it takes
// away is a rounding. Only slivers of fluid nodes: one with wall nodes lies on the wall, and
// its other faces would be free surface there, a fluid node on the floor held at zero
// pressure (measured on rzadkiewicz-3d at h = 10 cm: the sand +9% by 0.52 s, 34 m/s). Kept, such a sliver lies in the free surface, and the volume
// correction could move none of its nodes without turning it over. Dropping one can expose
// the next one of a row of slivers in the same plane: passes until none is left.
template <int Dim>
void drop_surface_slivers(Triangulation<Dim>& t, const std::vector<typename Cgal<Dim>::Cell>& cells, const Nodes<Dim>& nodes,
                          RemeshStats& stats) {
  stats.dropped_slivers = 0;
  // Only a kept flat sliver of fluid nodes can go, and the passes change no cell's nodes:
  // those are found once, on the threads (a test of every cell in every pass was 0.19 s of a
  // 207k-node remesh), and each pass tests their exposed faces in iteration order, as a pass
  // over all cells did.
  const auto candidates = indices_where(cells.size(), [&](std::size_t k) {
    const auto c = cells[k];
    if (!kept_status(c->info())) return false;
    const auto ids = cell_nodes<Dim>(c);
    if (std::any_of(ids.begin(), ids.end(), [&](std::int32_t i) { return is_rigid(nodes.kind[static_cast<std::size_t>(i)]); })) return false;
    return is_flat_sliver<Dim>(positions(nodes, ids));
  });
  for (int pass = 0; pass < 8; ++pass) {
    std::size_t dropped = 0;
    for (const auto k : candidates) {
      const auto c = cells[k];
      if (!kept_status(c->info())) continue;
      int exposed = 0;
      for (int j = 0; j <= Dim; ++j) {
        const auto nb = c->neighbor(j);
        if (t.is_infinite(nb) || !kept_status(nb->info())) ++exposed;
      }
      if (exposed < 2) continue;
      c->info() = no_index;
      ++dropped;
    }
    stats.dropped_slivers += dropped;
    if (dropped == 0) break;
  }
}

// Element numbers in iteration order for the kept cells (the cell info; no_index for the
// others), and the count of dropped cells of rigid nodes only. On the threads, each taking a
// block of cells: a block's numbers start after the kept cells of the blocks before it.
template <int Dim>
std::size_t number_kept_cells(const std::vector<typename Cgal<Dim>::Cell>& cells, const Nodes<Dim>& nodes, RemeshStats& stats) {
  std::size_t dropped_rigid = 0;
  const auto count_kept = [&](std::size_t first, std::size_t last) {
    std::size_t kept = 0, rigid = 0;
    for (std::size_t k = first; k < last; ++k) {
      if (kept_status(cells[k]->info())) {
        ++kept;
        continue;
      }
      const auto ids = cell_nodes<Dim>(cells[k]);
      if (std::all_of(ids.begin(), ids.end(), [&](std::int32_t i) { return is_rigid(nodes.kind[static_cast<std::size_t>(i)]); }))
        ++rigid;
    }
    std::atomic_ref<std::size_t>(dropped_rigid).fetch_add(rigid, std::memory_order_relaxed);
    return kept;
  };
  const auto number = [&](std::size_t first, std::size_t last, std::size_t start) {
    auto next = static_cast<std::int32_t>(start);
    for (std::size_t k = first; k < last; ++k) {
      auto& info = cells[k]->info();
      info = kept_status(info) ? next++ : no_index;
    }
  };
  const std::size_t kept = count_then_fill(cells.size(), count_kept, [](std::size_t) {}, number);
  stats.dropped_rigid = dropped_rigid;
  return kept;
}

// The alpha-shape and rigid filters: the cell info becomes the element index (-1: dropped).
//
// Simplices made only of rigid nodes are walls and are dropped, with one exception: the
// wedge that Delaunay puts where two walls meet (the edges of a box, the foot of a dam on
// the terrain) lies inside the fluid domain, and dropping it under water would remove a
// strip of water volume along every such edge (8.3% of a 4-element-wide gmsh cube, see
// tests/unit/mesh). Such a simplex is kept when it passes the alpha test, lies on the fluid
// side of its nodes' wall normals, and is connected to a kept simplex that has a fluid node
// through at most wedge_layers such wedges: wetted wall corners are water, dry ones are not.
template <int Dim>
void filter_cells(Triangulation<Dim>& t, const std::vector<typename Cgal<Dim>::Cell>& cells, const Nodes<Dim>& nodes, const WetWalls& wet,
                  const PreviousDomain<Dim>& domain, const std::vector<std::int32_t>& origin, const RemeshSettings& settings,
                  RemeshStats& stats) {
  stats.dropped_alpha = stats.dropped_rigid = stats.dropped_dry = stats.dropped_bridges = 0;
  // Each cell's status depends on its own nodes only: the cells on all threads (`cells`: the
  // handles in iteration order; CGAL's container has no random access). The later passes
  // read the neighbours' statuses and stay serial, over the few cells they can change.
  const auto count = static_cast<std::ptrdiff_t>(cells.size());
  std::size_t dropped_alpha = 0, dropped_dry = 0, dropped_bridges = 0;
#pragma omp parallel for schedule(static) reduction(+ : dropped_alpha, dropped_dry, dropped_bridges)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const auto c = cells[static_cast<std::size_t>(k)];
    const auto ids = cell_nodes<Dim>(c);
    const auto p = positions(nodes, ids);
    const bool all_rigid = std::all_of(ids.begin(), ids.end(), [&](std::int32_t i) { return is_rigid(nodes.kind[static_cast<std::size_t>(i)]); });
    const bool alpha_ok = circumradius<Dim>(p) <= settings.alpha * mean_h(nodes, ids);
    if (all_rigid) {
      // A wedge between walls is water only where the water already is: all its nodes wet.
      const bool wetted = wet.all_wet() || std::all_of(ids.begin(), ids.end(), [&](std::int32_t i) { return wet.wet(i); });
      c->info() = alpha_ok && wetted && inside_walls<Dim>(nodes, ids, p) ? status_wall_wedge : no_index;
    } else if (!alpha_ok && !wall_contact_sliver<Dim>(nodes, wet, ids, p, settings.alpha)) {
      c->info() = no_index;
      ++dropped_alpha;
    } else if (spans_air_to_dry_wall<Dim>(nodes, wet, ids, settings.wall_contact_distance)) {
      c->info() = no_index;
      ++dropped_dry;
    } else if (bridges_to_walls<Dim>(nodes, domain, origin, ids, p, settings.wall_touch_distance)) {
      c->info() = no_index;
      ++dropped_bridges;
    } else {
      c->info() = status_fluid;
    }
  }
  stats.dropped_alpha = dropped_alpha;
  stats.dropped_dry = dropped_dry;
  stats.dropped_bridges = dropped_bridges;
  // Wedges are kept layer by layer from the fluid cells, so a wedge reached in layer l has a
  // path of at most l wedges to the water. Statuses of layer l: status_wedge_kept - l.
  const auto kept_before = [](std::int32_t status, int layer) {
    return status == status_fluid || (status <= status_wedge_kept - 1 && status > status_wedge_kept - layer);
  };
  const auto wedges = indices_where(cells.size(), [&](std::size_t k) { return cells[k]->info() == status_wall_wedge; });
  for (int layer = 1; layer <= wedge_layers; ++layer) {
    bool grew = false;
    for (const auto k : wedges) {
      const auto c = cells[k];
      if (c->info() != status_wall_wedge) continue;
      for (int j = 0; j <= Dim; ++j) {
        const auto nb = c->neighbor(j);
        if (!t.is_infinite(nb) && kept_before(nb->info(), layer)) {
          c->info() = status_wedge_kept - layer;
          grew = true;
          break;
        }
      }
    }
    if (!grew) break;
  }
  drop_surface_slivers<Dim>(t, cells, nodes, stats);
  stats.elements = number_kept_cells<Dim>(cells, nodes, stats);
  stats.delaunay_cells = Cgal<Dim>::cell_count(t);
}

// Majority material of the fluid nodes, ties to the lowest index (see remesh.hpp).
template <int Dim>
std::int32_t element_material(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids) {
  std::int32_t best = no_index;
  int best_votes = 0;
  for (const auto i : ids) {
    const std::int32_t m = nodes.material[static_cast<std::size_t>(i)];
    if (is_rigid(nodes.kind[static_cast<std::size_t>(i)]) || m < 0) continue;
    int votes = 0;
    for (const auto j : ids)
      if (!is_rigid(nodes.kind[static_cast<std::size_t>(j)]) && nodes.material[static_cast<std::size_t>(j)] == m) ++votes;
    if (votes > best_votes || (votes == best_votes && m < best)) {
      best = m;
      best_votes = votes;
    }
  }
  return best;
}

// Face of cell c opposite its vertex `skip`, oriented with the outward normal.
template <int Dim>
std::array<std::int32_t, Dim> outward_face(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids, int skip) {
  std::array<std::int32_t, Dim> f{};
  for (int k = 0, j = 0; k <= Dim; ++k)
    if (k != skip) f[static_cast<std::size_t>(j++)] = ids[static_cast<std::size_t>(k)];
  const auto& opposite = nodes.x[static_cast<std::size_t>(ids[static_cast<std::size_t>(skip)])];
  const auto& a = nodes.x[static_cast<std::size_t>(f[0])];
  const auto& b = nodes.x[static_cast<std::size_t>(f[1])];
  Vec<Dim> normal{};
  if constexpr (Dim == 2) {
    normal = {b[1] - a[1], -(b[0] - a[0])};  // right of a->b
  } else {
    normal = cross(sub(b, a), sub(nodes.x[static_cast<std::size_t>(f[2])], a));
  }
  if (dot(normal, sub(a, opposite)) < 0.0) std::swap(f[0], f[1]);
  return f;
}

// Elements, their materials, boundary faces and node flags from the filtered triangulation.
// On the threads, each taking a block of the kept cells (element order = iteration order):
// an element is written by one thread, a block's boundary faces go after those of the blocks
// before it (the order of a serial pass), and the node flags are only ever set to 1.
template <int Dim>
void extract(const Triangulation<Dim>& t, const std::vector<typename Cgal<Dim>::Cell>& cells, ParticleMesh<Dim>& mesh, RemeshStats& stats) {
  Nodes<Dim>& nodes = mesh.nodes;
  Elements<Dim>& elements = mesh.elements;
  BoundaryFaces<Dim>& boundary = mesh.boundary;
  const auto kept = indices_where(cells.size(), [&](std::size_t k) { return cells[k]->info() != no_index; });
  elements.nodes.resize(kept.size());
  elements.material.resize(kept.size());
  std::vector<std::uint8_t> in_element(nodes.size(), 0);
  std::fill(nodes.free_surface.begin(), nodes.free_surface.end(), std::uint8_t{0});
  const auto set = [](std::uint8_t& flag) { std::atomic_ref<std::uint8_t>(flag).store(1, std::memory_order_relaxed); };
  const auto on_boundary = [&](const typename Cgal<Dim>::Cell& c, int k) {
    const auto neighbour = c->neighbor(k);
    return t.is_infinite(neighbour) || neighbour->info() == no_index;
  };
  // A block's elements and its boundary-face count, then (offsets known) its faces.
  const auto write_elements = [&](std::size_t first, std::size_t last) {
    std::size_t faces = 0;
    for (std::size_t e = first; e < last; ++e) {
      const auto c = cells[kept[e]];
      const auto ids = cell_nodes<Dim>(c);
      elements.nodes[e] = ids;
      elements.material[e] = element_material(nodes, ids);  // no_index: a wall wedge, no fluid node votes
      for (const auto i : ids) set(in_element[static_cast<std::size_t>(i)]);
      for (int k = 0; k <= Dim; ++k) faces += on_boundary(c, k) ? 1 : 0;
    }
    return faces;
  };
  const auto size_faces = [&](std::size_t faces) {
    boundary.nodes.resize(faces);
    boundary.element.resize(faces);
    boundary.free_surface.resize(faces);
  };
  std::size_t free_faces = 0;
  const auto write_faces = [&](std::size_t first, std::size_t last, std::size_t f) {
    std::size_t free_here = 0;
    for (std::size_t e = first; e < last; ++e) {
      const auto c = cells[kept[e]];
      const auto ids = elements.nodes[e];
      for (int k = 0; k <= Dim; ++k) {
        if (!on_boundary(c, k)) continue;
        const auto face = outward_face(nodes, ids, k);
        const bool free = std::any_of(face.begin(), face.end(), [&](std::int32_t i) { return !is_rigid(nodes.kind[static_cast<std::size_t>(i)]); });
        boundary.nodes[f] = face;
        boundary.element[f] = c->info();
        boundary.free_surface[f++] = free ? 1 : 0;
        if (!free) continue;
        ++free_here;
        for (const auto i : face)
          if (!is_rigid(nodes.kind[static_cast<std::size_t>(i)])) set(nodes.free_surface[static_cast<std::size_t>(i)]);
      }
    }
    std::atomic_ref<std::size_t>(free_faces).fetch_add(free_here, std::memory_order_relaxed);
  };
  count_then_fill(kept.size(), write_elements, size_faces, write_faces);
  stats.free_surface_faces = free_faces;
  std::vector<typename Cgal<Dim>::Cell> wedges;
  for (std::size_t e = 0; e < kept.size(); ++e)
    if (elements.material[e] == no_index) wedges.push_back(cells[kept[e]]);
  // Wall wedges take the material of a kept neighbour, layer by layer as they were kept
  // (element index = cell info, both in iteration order).
  for (int layer = 0; layer < wedge_layers && !wedges.empty(); ++layer)
    for (const auto& c : wedges) {
      auto& material = elements.material[static_cast<std::size_t>(c->info())];
      for (int k = 0; k <= Dim && material == no_index; ++k) {
        const auto nb = c->neighbor(k);
        if (!t.is_infinite(nb) && nb->info() != no_index) material = elements.material[static_cast<std::size_t>(nb->info())];
      }
    }
  stats.boundary_faces = boundary.size();
  stats.free_surface_nodes = stats.isolated_nodes = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    // Rigid nodes in no element stay where the wall puts them: only fluid nodes fly.
    nodes.isolated[i] = (!in_element[i] && !is_rigid(nodes.kind[i])) ? 1 : 0;
    stats.isolated_nodes += nodes.isolated[i];
    stats.free_surface_nodes += nodes.free_surface[i];
  }
}

// Keeps the nodes with keep[i] (in order) and appends `added`; returns old -> new index.
template <int Dim>
std::vector<std::int32_t> compact_nodes(Nodes<Dim>& nodes, const std::vector<char>& keep, const Nodes<Dim>& added) {
  std::vector<std::int32_t> new_index(nodes.size(), no_index);
  std::size_t next = 0;
  const auto move_all = [&](auto& field, const auto& extra) {
    std::size_t w = 0;
    for (std::size_t r = 0; r < field.size(); ++r)
      if (keep[r]) field[w++] = field[r];
    field.resize(w);
    field.insert(field.end(), extra.begin(), extra.end());
  };
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (keep[i]) new_index[i] = static_cast<std::int32_t>(next++);
  move_all(nodes.x, added.x);
  move_all(nodes.v, added.v);
  move_all(nodes.v_old, added.v_old);
  move_all(nodes.x_old, added.x_old);
  move_all(nodes.normal, added.normal);
  move_all(nodes.p, added.p);
  move_all(nodes.p_old, added.p_old);
  move_all(nodes.kind, added.kind);
  move_all(nodes.group, added.group);
  move_all(nodes.material, added.material);
  move_all(nodes.free_surface, added.free_surface);
  move_all(nodes.isolated, added.isolated);
  move_all(nodes.h, added.h);
  // Time-integration history of the scheme: present once the time loop has started.
  if (!nodes.a.empty()) move_all(nodes.a, added.a);
  if (!nodes.p_rate.empty()) move_all(nodes.p_rate, added.p_rate);
  return new_index;
}

// A new fluid node at the mean of nodes `ids` (an edge's midpoint), with the P1 interpolation
// of every field there: the mean of the values at those nodes.
template <int Dim, std::size_t N>
void push_interpolated(Nodes<Dim>& added, const Nodes<Dim>& nodes, const std::array<std::int32_t, N>& ids, std::int32_t material) {
  constexpr double w = 1.0 / N;
  Vec<Dim> x{}, v{}, v_old{}, x_old{}, a{};
  double p = 0.0, p_old = 0.0, h = 0.0, p_rate = 0.0;
  const bool history = !nodes.a.empty();
  for (const auto id : ids) {
    const auto i = static_cast<std::size_t>(id);
    if (history) {
      a = add(a, scale(nodes.a[i], w));
      p_rate += w * nodes.p_rate[i];
    }
    x = add(x, scale(nodes.x[i], w));
    x_old = add(x_old, scale(nodes.x_old[i], w));
    v = add(v, scale(nodes.v[i], w));
    v_old = add(v_old, scale(nodes.v_old[i], w));
    p += w * nodes.p[i];
    p_old += w * nodes.p_old[i];
    h += w * nodes.h[i];
  }
  added.x.push_back(x);
  added.x_old.push_back(x_old);
  added.v.push_back(v);
  added.v_old.push_back(v_old);
  added.normal.push_back(Vec<Dim>{});
  added.p.push_back(p);
  added.p_old.push_back(p_old);
  added.kind.push_back(NodeKind::fluid);
  added.group.push_back(BoundaryGroup::none);
  added.material.push_back(material);
  added.free_surface.push_back(0);
  added.isolated.push_back(0);
  added.h.push_back(h);
  if (history) {
    added.a.push_back(a);
    added.p_rate.push_back(p_rate);
  }
}

// Rigid nodes under the fluid: in an element of the previous mesh with a fluid node below
// its free surface (not flagged free surface). A wall node that only surface nodes reach lies
// ahead of the water's front or above its surface. Stricter than WetWalls, which the filter
// uses (any element of the previous mesh): a contact-line wedge touches its wall node, so that
// node is wet for the filter, but splitting the wedge's edge would still put a node in the gap.
template <int Dim>
std::vector<char> rigid_nodes_under_fluid(const ParticleMesh<Dim>& mesh) {
  const Nodes<Dim>& nodes = mesh.nodes;
  std::vector<char> wet(nodes.size(), 0);
  for (const auto& element : mesh.elements.nodes) {
    const bool under_surface = std::any_of(element.begin(), element.end(), [&](std::int32_t i) {
      return !is_rigid(nodes.kind[static_cast<std::size_t>(i)]) && nodes.free_surface[static_cast<std::size_t>(i)] == 0;
    });
    if (!under_surface) continue;
    for (const auto i : element) wet[static_cast<std::size_t>(i)] = 1;
  }
  return wet;
}

// Whether node insertion may split the edge i-j. Not a wall edge (both rigid). Not an edge
// from a free-surface fluid node to a dry rigid node either: such an edge spans the gap
// between the water's surface and a wall node ahead of or above it (the element the alpha
// shape keeps where the surface meets a wall, a contact-line wedge), and its midpoint would
// be a new fluid node out in that gap, half an edge ahead of the water, that the next remesh
// joins to the wall nodes beyond. Measured on the 3D dam break (tests/validation/dambreak,
// h = a/5): the front ran from 5.3 h to 9.2 h in 0.2 in T through such nodes, moving at
// 0.02 m/s, and the same nodes stacked up the side walls above the surface (wall climbing).
template <int Dim>
bool splittable(const Nodes<Dim>& nodes, const std::vector<char>& under_fluid, std::size_t i, std::size_t j) {
  const bool rigid_i = is_rigid(nodes.kind[i]), rigid_j = is_rigid(nodes.kind[j]);
  if (rigid_i && rigid_j) return false;
  if (rigid_i) return under_fluid[i] || nodes.free_surface[j] == 0;
  if (rigid_j) return under_fluid[j] || nodes.free_surface[i] == 0;
  return true;
}

// Whether the midpoint of the edge i-j lies beyond a wall face of the input mesh, seen from
// a fluid end of the edge: the edge runs through the wall. The walls are the rigid faces of
// prep's mesh, coarser than the fluid's nodes on terrain (120 m faces under 60 m nodes on the
// demos), so an element of the alpha shape can reach over a convex bend of the terrain, and a
// node inserted on such an edge starts under the ground, where no wall contact holds it (it
// only stops paths that cross a face). Measured on the Vajont demo: 40 of the 41 fluid nodes
// that were under the terrain in the first 61 steps were inserted there (one came from a step;
// nodes were under the faces in 27 of the steps, and the terrain lift of
// solver/time/rigid_surface.hpp fired in 23).
template <int Dim>
bool midpoint_behind_wall(const WallContact<Dim>& walls, const Nodes<Dim>& nodes, std::size_t i, std::size_t j) {
  if (walls.empty()) return false;
  const auto middle = scale(add(nodes.x[i], nodes.x[j]), 0.5);
  for (const std::size_t k : {i, j}) {
    if (is_rigid(nodes.kind[k])) continue;
    const auto path = sub(middle, nodes.x[k]);
    const double length = norm(path);
    if (length > 0.0 && walls.admissible_length(nodes.x[k], scale(path, 1.0 / length), length, 0.0) < length) return true;
  }
  return false;
}

// Node removal and insertion (see remesh.hpp), decided on the mesh of the previous step
// with the nodes where the step moved them, before the new triangulation is built: nodes
// that came close were neighbours in that mesh, and elements that grew are its elements.
// Deciding there, rather than on the new triangulation, means one Delaunay build with the
// final nodes instead of a build followed by CGAL vertex removals and insertions, which
// cost about 0.3 ms each in 3D (measured: remesh 2.1x the bare Delaunay with 1% of the
// nodes removed, against 1.3x this way; bench/remesh). Returns the old -> new node numbers
// (-1: removed), empty when nothing changed.
template <int Dim>
std::vector<std::int32_t> manage_nodes(const ParticleMesh<Dim>& mesh, Nodes<Dim>& nodes, const WallContact<Dim>& walls,
                                       const RemeshSettings& settings, RemeshStats& stats) {
  const std::size_t n = nodes.size();
  const auto& elements = mesh.elements.nodes;
  for (const auto& element : elements)
    for (const auto i : element)
      if (i < 0 || static_cast<std::size_t>(i) >= n) return {};  // not this cloud's mesh: nothing to decide on
  // Without boundary faces (a mesh the remesher did not build, e.g. prep's) the free surface
  // is unknown, and a surface node could be taken for an interior one: nothing is decided.
  if (mesh.boundary.size() == 0) return {};

  // Interior nodes of the previous mesh: in an element, not on its free surface or walls.
  std::vector<char> in_element(n, 0), on_boundary(n, 0);
  for (const auto& element : elements)
    for (const auto i : element) in_element[static_cast<std::size_t>(i)] = 1;
  for (const auto& face : mesh.boundary.nodes)
    for (const auto i : face)
      if (i >= 0 && static_cast<std::size_t>(i) < n) on_boundary[static_cast<std::size_t>(i)] = 1;
  std::vector<char> keep(n, 1), protect(n, 0);
  const auto removable = [&](std::size_t k) {
    return keep[k] && !protect[k] && !is_rigid(nodes.kind[k]) && in_element[k] && !on_boundary[k] && !nodes.free_surface[k];
  };
  const auto close = [&](std::size_t ia, std::size_t ib) {
    const double limit = settings.removal_distance * 0.5 * (nodes.h[ia] + nodes.h[ib]);
    const auto d = sub(nodes.x[ia], nodes.x[ib]);
    return dot(d, d) < limit * limit;
  };
  // The decisions depend on the ones before (keep, protect): the elements with a close pair
  // are found on the threads, then decided on in element order, as a pass over all did.
  const auto with_close_pair = indices_where(elements.size(), [&](std::size_t e) {
    const auto& element = elements[e];
    for (int a = 0; a <= Dim; ++a)
      for (int b = a + 1; b <= Dim; ++b)
        if (close(static_cast<std::size_t>(element[static_cast<std::size_t>(a)]), static_cast<std::size_t>(element[static_cast<std::size_t>(b)])))
          return true;
    return false;
  });
  std::size_t removed = 0;
  for (const auto e : with_close_pair) {
    const auto& element = elements[e];
    for (int a = 0; a <= Dim; ++a)
      for (int b = a + 1; b <= Dim; ++b) {
        const auto ia = static_cast<std::size_t>(element[static_cast<std::size_t>(a)]);
        const auto ib = static_cast<std::size_t>(element[static_cast<std::size_t>(b)]);
        if (!keep[ia] || !keep[ib] || !close(ia, ib)) continue;
        const std::size_t first = std::max(ia, ib), second = std::min(ia, ib);  // higher index goes
        const std::size_t victim = removable(first) ? first : removable(second) ? second : n;
        if (victim == n) continue;
        keep[victim] = 0;
        protect[victim == ia ? ib : ia] = 1;  // its partner stays
        ++removed;
      }
  }

  // Elements grown too large, or stretched (longest edge above insertion_edge_ratio
  // sqrt(Dim) h, ahead of the alpha test which would drop them), get a node at the
  // midpoint of their longest edge that is not a wall edge, unless that edge runs through a
  // wall (midpoint_behind_wall: then none). A midpoint lies on its edge:
  // on a boundary edge it stays on the boundary, elsewhere it is inside the domain, so
  // the domain does not change; shared edges are split once.
  struct Split {
    std::array<std::int32_t, 2> edge;
    std::int32_t material;
  };
  const auto under_fluid = rigid_nodes_under_fluid(mesh);
  const double size_ratio = std::pow(settings.insertion_size_ratio, Dim);
  const double edge_ratio = settings.insertion_edge_ratio * std::sqrt(static_cast<double>(Dim));
  // Each element decides alone (keep is final here): on the threads, the splits in element order.
  auto splits = collect_in_order<Split>(elements.size(), [&](std::size_t e, std::vector<Split>& out) {
    const auto& ids = elements[e];
    if (std::any_of(ids.begin(), ids.end(), [&](std::int32_t i) { return !keep[static_cast<std::size_t>(i)]; })) return;
    const double h = mean_h(nodes, ids);
    std::array<std::int32_t, 2> longest{-1, -1};
    double longest_length = 0.0;
    for (int a = 0; a <= Dim; ++a)
      for (int b = a + 1; b <= Dim; ++b) {
        const auto ia = ids[static_cast<std::size_t>(a)], ib = ids[static_cast<std::size_t>(b)];
        if (!splittable(nodes, under_fluid, static_cast<std::size_t>(ia), static_cast<std::size_t>(ib))) continue;
        const double l = distance(nodes.x[static_cast<std::size_t>(ia)], nodes.x[static_cast<std::size_t>(ib)]);
        if (l > longest_length) {
          longest_length = l;
          longest = {std::min(ia, ib), std::max(ia, ib)};
        }
      }
    if (longest[0] < 0) return;
    const bool stretched = longest_length > edge_ratio * h;
    const bool large = std::abs(simplex_measure<Dim>(positions(nodes, ids))) > size_ratio * regular_simplex_measure<Dim>(h);
    if (!stretched && !large) return;
    // Not split at all: a shorter edge instead leaves the element stretched over the bend,
    // split again at every remesh (measured on the Tujunga demo: the nodes went from 1 965 to
    // 12 275 in six steps at 30 s, and the run diverged). The alpha test drops it when it
    // stretches further.
    if (midpoint_behind_wall(walls, nodes, static_cast<std::size_t>(longest[0]), static_cast<std::size_t>(longest[1]))) return;
    const std::int32_t material = e < mesh.elements.material.size() ? mesh.elements.material[e] : no_index;
    out.push_back({longest, material >= 0 ? material : element_material(nodes, ids)});
  });
  // Each edge once, in edge order (deterministic), with the material of its first element.
  std::stable_sort(splits.begin(), splits.end(), [](const Split& a, const Split& b) { return a.edge < b.edge; });
  Nodes<Dim> added;
  for (std::size_t k = 0; k < splits.size(); ++k)
    if (k == 0 || splits[k].edge != splits[k - 1].edge) push_interpolated(added, nodes, splits[k].edge, splits[k].material);
  stats.nodes_removed = removed;
  stats.nodes_inserted = added.size();
  if (removed == 0 && added.size() == 0) return {};
  return compact_nodes(nodes, keep, added);
}

// Fluid nodes that Delaunay did not take (they coincide with another node) are removed, and
// the vertex infos renumbered. Rigid duplicates stay (in no element, they do not fly).
template <int Dim>
std::vector<std::int32_t> drop_duplicates(Triangulation<Dim>& t, Nodes<Dim>& nodes, RemeshStats& stats) {
  const std::size_t n = nodes.size();
  std::vector<char> in_triangulation(n, 0);
  for (auto v : t.finite_vertex_handles()) in_triangulation[static_cast<std::size_t>(v->info())] = 1;
  std::vector<char> keep(n, 1);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!in_triangulation[i] && !is_rigid(nodes.kind[i])) {
      keep[i] = 0;
      ++dropped;
    }
  stats.nodes_removed += dropped;
  if (dropped == 0) return {};
  const auto new_index = compact_nodes(nodes, keep, Nodes<Dim>{});
  for (auto v : t.finite_vertex_handles()) v->info() = new_index[static_cast<std::size_t>(v->info())];
  return new_index;
}

// The previous step's mesh, kept through the rebuild: its volume per material is what the
// rebuilt mesh must keep, and with several materials it tells each new element its material.
template <int Dim>
struct PreviousMesh {
  bool valid = false;                                    // the mesh handed in indexes these nodes
  bool built_by_remesher = false;                        // it has boundary faces
  std::vector<double> volume;                            // per material bucket (material_buckets)
  std::vector<std::array<std::int32_t, Dim + 1>> elements;  // kept only with several materials
  std::vector<std::int32_t> material;
};

// Volume buckets: one per material of the table, the last one for elements of no material.
template <int Dim>
std::size_t material_buckets(const ParticleMesh<Dim>& mesh) {
  std::size_t count = mesh.material_names.size();
  for (const auto m : mesh.elements.material) count = std::max(count, static_cast<std::size_t>(std::max(m, -1) + 1));
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (!is_rigid(mesh.nodes.kind[i])) count = std::max(count, static_cast<std::size_t>(std::max(mesh.nodes.material[i], -1) + 1));
  return count + 1;
}

std::size_t bucket_of(std::int32_t material, std::size_t buckets) {
  return material >= 0 && static_cast<std::size_t>(material) + 1 < buckets ? static_cast<std::size_t>(material) : buckets - 1;
}

template <int Dim>
double element_volume(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim + 1>& ids) {
  return std::abs(simplex_measure<Dim>(positions(nodes, ids)));
}

// The elements' volumes on the threads, summed in element order: the same bits whatever the
// thread count.
template <int Dim>
std::vector<double> volume_per_bucket(const ParticleMesh<Dim>& mesh, std::size_t buckets) {
  const auto count = static_cast<std::ptrdiff_t>(mesh.elements.size());
  std::vector<double> each(mesh.elements.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t e = 0; e < count; ++e)
    each[static_cast<std::size_t>(e)] = element_volume(mesh.nodes, mesh.elements.nodes[static_cast<std::size_t>(e)]);
  std::vector<double> volume(buckets, 0.0);
  for (std::size_t e = 0; e < each.size(); ++e) {
    const std::int32_t m = e < mesh.elements.material.size() ? mesh.elements.material[e] : no_index;
    volume[bucket_of(m, buckets)] += each[e];
  }
  return volume;
}

// Whether more than one material is present: only then do elements need the previous mesh
// to know their material (a single material is the same whatever the rule).
template <int Dim>
bool several_materials(const ParticleMesh<Dim>& mesh) {
  std::int32_t first = no_index;
  const auto differs = [&](std::int32_t m) {
    if (m < 0) return false;
    if (first < 0) first = m;
    return m != first;
  };
  for (const auto m : mesh.elements.material)
    if (differs(m)) return true;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (!is_rigid(mesh.nodes.kind[i]) && differs(mesh.nodes.material[i])) return true;
  return false;
}

template <int Dim>
PreviousMesh<Dim> previous_mesh(const ParticleMesh<Dim>& mesh, std::size_t buckets) {
  PreviousMesh<Dim> previous;
  const auto n = static_cast<std::int32_t>(mesh.nodes.size());
  if (mesh.elements.size() == 0 || mesh.elements.material.size() != mesh.elements.size()) return previous;
  for (const auto& element : mesh.elements.nodes)
    for (const auto i : element)
      if (i < 0 || i >= n) return previous;  // not this cloud's mesh
  previous.valid = true;
  previous.built_by_remesher = mesh.boundary.size() > 0;
  previous.volume = volume_per_bucket(mesh, buckets);
  if (several_materials(mesh)) {
    previous.elements = mesh.elements.nodes;
    previous.material = mesh.elements.material;
  }
  return previous;
}

// Node renumbering (old -> new, -1: removed) applied to the previous elements; those that
// lost a node go (their space is then "not covered" for the material transfer).
template <int Dim>
void renumber_previous(PreviousMesh<Dim>& previous, const std::vector<std::int32_t>& new_index) {
  if (new_index.empty() || previous.elements.empty()) return;
  std::size_t w = 0;
  for (std::size_t e = 0; e < previous.elements.size(); ++e) {
    auto element = previous.elements[e];
    bool kept = true;
    for (auto& i : element) {
      i = new_index[static_cast<std::size_t>(i)];
      kept = kept && i >= 0;
    }
    if (!kept) continue;
    previous.elements[w] = element;
    previous.material[w++] = previous.material[e];
  }
  previous.elements.resize(w);
  previous.material.resize(w);
}

// Element materials from the previous mesh (several materials only; see remesh.hpp): an
// element that was already there keeps its material; any other takes the material of the
// previous element holding its centroid, searched among the previous elements around its
// nodes. Elements the previous mesh did not cover keep the majority rule of extract();
// returns their volume per material bucket (new domain, which no previous volume accounts for).
template <int Dim>
std::vector<double> transfer_materials(ParticleMesh<Dim>& mesh, const PreviousMesh<Dim>& previous, std::size_t buckets, RemeshStats& stats) {
  std::vector<double> uncovered(buckets, 0.0);
  const std::size_t n = mesh.nodes.size();
  // Previous elements around each node (compressed rows).
  std::vector<std::size_t> start(n + 1, 0);
  for (const auto& element : previous.elements)
    for (const auto i : element) ++start[static_cast<std::size_t>(i) + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::int32_t> around(start[n]);
  auto fill = start;
  for (std::size_t e = 0; e < previous.elements.size(); ++e)
    for (const auto i : previous.elements[e]) around[fill[static_cast<std::size_t>(i)]++] = static_cast<std::int32_t>(e);

  const auto sorted = [](std::array<std::int32_t, Dim + 1> a) {
    std::sort(a.begin(), a.end());
    return a;
  };
  stats.materials_transferred = 0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& ids = mesh.elements.nodes[e];
    const auto key = sorted(ids);
    std::int32_t found = no_index;
    const auto first = static_cast<std::size_t>(key[0]);
    for (std::size_t k = start[first]; k < start[first + 1] && found < 0; ++k)
      if (sorted(previous.elements[static_cast<std::size_t>(around[k])]) == key) found = around[k];
    if (found < 0) {
      const Vec<Dim> c = centroid<Dim>(positions(mesh.nodes, ids));
      for (int v = 0; v <= Dim && found < 0; ++v) {
        const auto node = static_cast<std::size_t>(ids[static_cast<std::size_t>(v)]);
        for (std::size_t k = start[node]; k < start[node + 1] && found < 0; ++k)
          if (contains<Dim>(positions(mesh.nodes, previous.elements[static_cast<std::size_t>(around[k])]), c)) found = around[k];
      }
    }
    if (found < 0 || previous.material[static_cast<std::size_t>(found)] < 0) {
      uncovered[bucket_of(mesh.elements.material[e], buckets)] += element_volume(mesh.nodes, ids);
      continue;
    }
    mesh.elements.material[e] = previous.material[static_cast<std::size_t>(found)];
    ++stats.materials_transferred;
  }
  return uncovered;
}

// The volume correction (see remesh.hpp): groups of nodes move along their own direction,
// by one offset per group, until each material has its target volume again. The groups:
//   - the fluid nodes on the free surface (on a face of fluid nodes only), one group per
//     material of the node, along the outward normal: what changes the domain;
//   - the interior nodes of the interface between two materials a < b (fluid nodes on a
//     face shared by an element of a and one of b, on no boundary face), one group per
//     pair, along the normal from a into b: a move there changes how the domain is shared
//     between a and b, never the domain, so it is the only way to give a material without
//     free surface (a slide under water) its volume back.
struct OffsetGroups {
  std::vector<std::int32_t> node;    // the moved nodes, in node order
  std::vector<std::size_t> group;    // the group of each
  std::size_t count = 0;
};

template <int Dim>
struct OffsetDirections {
  OffsetGroups groups;
  std::vector<Vec<Dim>> direction;   // unit direction of each moved node
};

// Normal of an oriented face (boundary convention of remesh.hpp), of length its measure.
template <int Dim>
Vec<Dim> face_normal(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim>& face) {
  const auto& a = nodes.x[static_cast<std::size_t>(face[0])];
  const auto& b = nodes.x[static_cast<std::size_t>(face[1])];
  if constexpr (Dim == 2) return {b[1] - a[1], -(b[0] - a[0])};  // right of a->b
  else return scale(cross(sub(b, a), sub(nodes.x[static_cast<std::size_t>(face[2])], a)), 0.5);
}

// Area-weighted outward normals of the free-surface faces made of fluid nodes only (a face
// that touches a wall is not free to move), summed at their nodes.
template <int Dim>
std::vector<Vec<Dim>> free_surface_normals(const ParticleMesh<Dim>& mesh) {
  const Nodes<Dim>& nodes = mesh.nodes;
  std::vector<Vec<Dim>> weighted(nodes.size(), Vec<Dim>{});
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    const auto& face = mesh.boundary.nodes[f];
    if (!mesh.boundary.free_surface[f]) continue;
    if (std::any_of(face.begin(), face.end(), [&](std::int32_t i) { return is_rigid(nodes.kind[static_cast<std::size_t>(i)]); }))
      continue;
    const Vec<Dim> normal = face_normal<Dim>(nodes, face);
    for (const auto i : face) weighted[static_cast<std::size_t>(i)] = add(weighted[static_cast<std::size_t>(i)], normal);
  }
  return weighted;
}

// The faces shared by elements of two different materials a < b, oriented outward from the
// element of a (into b), with the pair numbered a * buckets + b. Faces are matched by
// sorting their node tuples, in element order: deterministic.
template <int Dim>
struct InterfaceFace {
  std::array<std::int32_t, Dim> nodes;
  std::size_t pair;
};

// Nodes that elements of two different materials share: only their elements can have an
// interface face (the sort below then sees the band along the interfaces, not the mesh).
template <int Dim>
std::vector<char> nodes_between_materials(const ParticleMesh<Dim>& mesh) {
  std::vector<std::int32_t> first(mesh.nodes.size(), no_index);
  std::vector<char> between(mesh.nodes.size(), 0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto m = mesh.elements.material[e];
    if (m < 0) continue;
    for (const auto i : mesh.elements.nodes[e]) {
      auto& f = first[static_cast<std::size_t>(i)];
      if (f == no_index) f = m;
      else if (f != m) between[static_cast<std::size_t>(i)] = 1;
    }
  }
  return between;
}

template <int Dim>
std::vector<InterfaceFace<Dim>> interface_faces(const ParticleMesh<Dim>& mesh, std::size_t buckets) {
  const auto between = nodes_between_materials(mesh);
  struct Face {
    std::array<std::int32_t, Dim> key;
    std::int32_t element;
    int skip;  // the element's vertex opposite the face
  };
  std::vector<Face> faces;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& ids = mesh.elements.nodes[e];
    if (std::none_of(ids.begin(), ids.end(), [&](std::int32_t i) { return between[static_cast<std::size_t>(i)] != 0; })) continue;
    for (int k = 0; k <= Dim; ++k) {
      Face f{{}, static_cast<std::int32_t>(e), k};
      for (int j = 0, w = 0; j <= Dim; ++j)
        if (j != k) f.key[static_cast<std::size_t>(w++)] = ids[static_cast<std::size_t>(j)];
      std::sort(f.key.begin(), f.key.end());
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.key != b.key ? a.key < b.key : a.element < b.element; });
  std::vector<InterfaceFace<Dim>> result;
  for (std::size_t k = 0; k + 1 < faces.size(); ++k) {
    if (faces[k].key != faces[k + 1].key) continue;
    const auto ma = mesh.elements.material[static_cast<std::size_t>(faces[k].element)];
    const auto mb = mesh.elements.material[static_cast<std::size_t>(faces[k + 1].element)];
    if (ma == mb || ma < 0 || mb < 0) continue;
    const Face& low = ma < mb ? faces[k] : faces[k + 1];
    const std::size_t pair = bucket_of(std::min(ma, mb), buckets) * buckets + bucket_of(std::max(ma, mb), buckets);
    result.push_back({outward_face(mesh.nodes, mesh.elements.nodes[static_cast<std::size_t>(low.element)], low.skip), pair});
  }
  return result;
}

// Area-weighted normals of the interface faces, from a into b, summed per node and pair:
// entries (node, pair, normal).
template <int Dim>
struct InterfaceEntry {
  std::int32_t node;
  std::size_t pair;
  Vec<Dim> normal;
};

template <int Dim>
std::vector<InterfaceEntry<Dim>> interface_normals(const ParticleMesh<Dim>& mesh, std::size_t buckets) {
  std::vector<InterfaceEntry<Dim>> entries;
  for (const auto& face : interface_faces(mesh, buckets)) {
    const Vec<Dim> normal = face_normal<Dim>(mesh.nodes, face.nodes);
    for (const auto i : face.nodes) entries.push_back({i, face.pair, normal});
  }
  return entries;
}

// What the last time step moved from one material to another (see remesh.hpp), per material
// bucket: its change over the step (the mesh handed in, at the step start Nodes::x_old and
// now) minus its share, in proportion to its volume, of the step's total change. Empty
// (nothing to undo) when the materials do not touch (no node shared by elements of two
// materials: each body keeps its own change, as with one material) or when x_old is not
// where this mesh was built (an element turned over there: a caller that does not record
// the step start).
template <int Dim>
std::vector<double> step_transfer(const ParticleMesh<Dim>& mesh, std::size_t buckets) {
  const Nodes<Dim>& nodes = mesh.nodes;
  if (nodes.x_old.size() != nodes.size()) return {};
  const auto between = nodes_between_materials(mesh);
  if (std::none_of(between.begin(), between.end(), [](char b) { return b != 0; })) return {};
  std::vector<double> start(buckets, 0.0), now(buckets, 0.0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& ids = mesh.elements.nodes[e];
    std::array<Vec<Dim>, Dim + 1> p{};
    for (int k = 0; k <= Dim; ++k) p[static_cast<std::size_t>(k)] = nodes.x_old[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])];
    const double measure = simplex_measure<Dim>(p);
    // A flat sliver may have been turned over by the last correction (restore_volume): its
    // signed measure, then and now, is its share.
    const bool sliver = is_flat_sliver<Dim>(p);
    if (!(measure > 0.0) && !sliver) return {};
    const std::size_t b = bucket_of(mesh.elements.material[e], buckets);
    start[b] += measure;
    now[b] += sliver ? simplex_measure<Dim>(positions(nodes, ids)) : element_volume(nodes, ids);
  }
  double start_total = 0.0, now_total = 0.0;
  for (std::size_t b = 0; b < buckets; ++b) {
    start_total += start[b];
    now_total += now[b];
  }
  std::vector<double> transfer(buckets, 0.0);
  for (std::size_t b = 0; b < buckets; ++b) transfer[b] = (now[b] - start[b]) - (now_total - start_total) * start[b] / start_total;
  return transfer;
}

// The moved nodes, their group and direction (see OffsetGroups). An interface node on the
// interfaces of several pairs moves with the one of largest area (the others' offsets do
// not move it); a node on the free surface or on any boundary face is no interface node.
template <int Dim>
OffsetDirections<Dim> offset_groups(const ParticleMesh<Dim>& mesh, std::size_t buckets, bool free_surface, bool interfaces) {
  const Nodes<Dim>& nodes = mesh.nodes;
  const std::size_t n = nodes.size();
  std::vector<Vec<Dim>> weighted(n, Vec<Dim>{});
  std::vector<std::size_t> group(n, 0);
  std::vector<double> weight(n, 0.0);
  if (free_surface) {
    weighted = free_surface_normals(mesh);
    for (std::size_t i = 0; i < n; ++i) {
      weight[i] = norm(weighted[i]);
      group[i] = bucket_of(nodes.material[i], buckets);
    }
  }
  if (interfaces) {
    std::vector<char> on_boundary(n, 0);
    for (const auto& face : mesh.boundary.nodes)
      for (const auto i : face) on_boundary[static_cast<std::size_t>(i)] = 1;
    auto entries = interface_normals(mesh, buckets);
    std::stable_sort(entries.begin(), entries.end(), [](const InterfaceEntry<Dim>& a, const InterfaceEntry<Dim>& b) {
      return a.node != b.node ? a.node < b.node : a.pair < b.pair;
    });
    for (std::size_t k = 0; k < entries.size();) {
      const auto i = static_cast<std::size_t>(entries[k].node);
      const std::size_t pair = entries[k].pair;
      Vec<Dim> sum{};
      for (; k < entries.size() && static_cast<std::size_t>(entries[k].node) == i && entries[k].pair == pair; ++k)
        sum = add(sum, entries[k].normal);
      if (is_rigid(nodes.kind[i]) || on_boundary[i] || nodes.free_surface[i] || !(norm(sum) > weight[i])) continue;
      weighted[i] = sum;
      weight[i] = norm(sum);
      group[i] = buckets + pair;
    }
  }
  OffsetDirections<Dim> result;
  result.groups.count = buckets + buckets * buckets;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(weight[i] > 0.0) || nodes.isolated[i]) continue;
    result.groups.node.push_back(static_cast<std::int32_t>(i));
    result.groups.group.push_back(group[i]);
    result.direction.push_back(scale(weighted[i], 1.0 / weight[i]));
  }
  return result;
}

// Solves the small dense system a x = b (Gaussian elimination, partial pivoting); a row or
// column of zeros (a group that moves nothing) gives x = 0 there.
std::vector<double> solve_dense(std::vector<std::vector<double>> a, std::vector<double> b) {
  const std::size_t n = b.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    std::swap(a[c], a[pivot]);
    std::swap(b[c], b[pivot]);
    if (!(std::abs(a[c][c]) > 0.0)) continue;
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(n, 0.0);
  for (std::size_t c = n; c-- > 0;) {
    if (!(std::abs(a[c][c]) > 0.0)) continue;
    double s = b[c];
    for (std::size_t k = c + 1; k < n; ++k) s -= a[c][k] * x[k];
    x[c] = s / a[c][c];
  }
  return x;
}

// One Newton step of the group offsets: the Jacobian J (material x group) of the volumes at
// the current positions is exact per node (a simplex's measure is affine in each of its
// vertices: moving node i by d changes it by measure(.., x_i + d, ..) - measure), summed over
// the nodes of each group. The step minimizes sum_m (J s + error)_m^2 / target_m^2, each
// material's error relative to its volume, so that when the equations cannot all hold (the
// interfaces alone cannot change the total) the small material is the one kept; a tiny
// diagonal term picks the step of the groups the errors do not determine (zero).
template <int Dim>
std::vector<double> newton_step(const ParticleMesh<Dim>& mesh, const OffsetDirections<Dim>& moved, const std::vector<char>& pinned,
                                const std::vector<std::int32_t>& slot, const std::vector<std::size_t>& touched,
                                const std::vector<double>& sliver_floor, const std::vector<double>& error,
                                const std::vector<double>& target) {
  const Nodes<Dim>& nodes = mesh.nodes;
  const std::size_t buckets = error.size(), groups = moved.groups.count;
  std::vector<std::vector<double>> jacobian(buckets, std::vector<double>(groups, 0.0));
  for (std::size_t t = 0; t < touched.size(); ++t) {
    const auto e = touched[t];
    const auto& ids = mesh.elements.nodes[e];
    const auto p = positions(nodes, ids);
    const double measure = simplex_measure<Dim>(p);
    const double sign = measure < 0.0 && !(sliver_floor[t] > 0.0) ? -1.0 : 1.0;  // slivers: signed (restore_volume)
    const std::size_t m = bucket_of(mesh.elements.material[e], buckets);
    for (int v = 0; v <= Dim; ++v) {
      const auto k = slot[static_cast<std::size_t>(ids[static_cast<std::size_t>(v)])];
      if (k < 0 || pinned[static_cast<std::size_t>(k)]) continue;
      auto q = p;
      q[static_cast<std::size_t>(v)] = add(q[static_cast<std::size_t>(v)], moved.direction[static_cast<std::size_t>(k)]);
      jacobian[m][moved.groups.group[static_cast<std::size_t>(k)]] += sign * (simplex_measure<Dim>(q) - measure);
    }
  }
  double total = 0.0;
  for (const double t : target) total += t;
  std::vector<std::vector<double>> normal(groups, std::vector<double>(groups, 0.0));
  std::vector<double> rhs(groups, 0.0);
  for (std::size_t m = 0; m < buckets; ++m) {
    const double scale_m = 1.0 / std::max(target[m], 1e-6 * total);
    for (std::size_t a = 0; a < groups; ++a) {
      const double ja = jacobian[m][a] * scale_m;
      if (ja == 0.0) continue;
      rhs[a] -= ja * error[m] * scale_m;
      for (std::size_t b = 0; b < groups; ++b) normal[a][b] += ja * jacobian[m][b] * scale_m;
    }
  }
  for (std::size_t a = 0; a < groups; ++a) normal[a][a] *= 1.0 + 1e-10;
  return solve_dense(std::move(normal), std::move(rhs));
}

// The offsets at which the moved nodes would come within the wall contact's clearance of a
// wall (solver/mesh/wall_contact.hpp), each way along their direction; infinite where no
// wall is in reach.
struct WallBounds {
  std::vector<double> lowest, highest;
  // Whether an offset is at (or, by rounding, past) node k's wall bound.
  bool reached(std::size_t k, double offset) const {
    if (lowest.empty()) return false;
    const double tolerance = 1e-12 * (std::abs(lowest[k]) + std::abs(highest[k]) + std::abs(offset));
    return offset >= highest[k] - tolerance || offset <= lowest[k] + tolerance;
  }
};

// The correction moves surface nodes outward, which where a free surface faces a wall (the
// underside of a thin tail or tongue lifting off the bed) is towards the wall, and inward,
// which in a film thinner than the offset is through the wall under it: a node closer to a
// wall than its offset would go through it (measured: the first nodes under the bed of
// cases/sliding-block came this way). So each node's offsets are bounded, as for the
// slivers above, by where its path comes within the contact's clearance of a wall.
template <int Dim>
WallBounds wall_bounds(const ParticleMesh<Dim>& mesh, const WallContact<Dim>& contact, const OffsetDirections<Dim>& moved,
                       std::vector<double>& lowest, std::vector<double>& highest) {
  WallBounds bounds;
  if (contact.empty()) return bounds;
  const std::size_t count = moved.groups.node.size();
  bounds.lowest.assign(count, -INFINITY);
  bounds.highest.assign(count, INFINITY);
  for (std::size_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(moved.groups.node[k]);
    const auto& x = mesh.nodes.x[i];
    const auto& d = moved.direction[k];
    const double gap = contact.clearance * mesh.nodes.h[i];
    const double up = contact.admissible_length(x, d, highest[k], gap);
    const double down = -contact.admissible_length(x, scale(d, -1.0), -lowest[k], gap);
    if (up < highest[k]) highest[k] = bounds.highest[k] = up;
    if (down > lowest[k]) lowest[k] = bounds.lowest[k] = down;
  }
  return bounds;
}

template <int Dim>
void restore_volume(ParticleMesh<Dim>& mesh, const WallContact<Dim>& walls, const std::vector<double>& target, bool free_surface,
                    bool interfaces, double max_offset, RemeshStats& stats) {
  Nodes<Dim>& nodes = mesh.nodes;
  const std::size_t n = nodes.size(), buckets = target.size();
  const OffsetDirections<Dim> moved = offset_groups(mesh, buckets, free_surface, interfaces);
  const std::size_t count = moved.groups.node.size();
  std::vector<char> is_moved(n, 0);
  std::vector<std::int32_t> slot(n, no_index);  // node -> index in moved
  for (std::size_t k = 0; k < count; ++k) {
    is_moved[static_cast<std::size_t>(moved.groups.node[k])] = 1;
    slot[static_cast<std::size_t>(moved.groups.node[k])] = static_cast<std::int32_t>(k);
  }
  // Elements touching a moved node change; the others give a constant part of the volume.
  // (Found and measured on the threads, the constant part summed in element order.)
  const std::size_t ne = mesh.elements.size();
  std::vector<double> untouched_volume(ne, -1.0);  // -1: touched
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(ne); ++k) {
    const auto& ids = mesh.elements.nodes[static_cast<std::size_t>(k)];
    if (std::none_of(ids.begin(), ids.end(), [&](std::int32_t i) { return is_moved[static_cast<std::size_t>(i)] != 0; }))
      untouched_volume[static_cast<std::size_t>(k)] = element_volume(nodes, ids);
  }
  std::vector<std::size_t> touched;
  std::vector<double> fixed(buckets, 0.0);
  for (std::size_t e = 0; e < ne; ++e) {
    if (untouched_volume[e] < 0.0)
      touched.push_back(e);
    else
      fixed[bucket_of(mesh.elements.material[e], buckets)] += untouched_volume[e];
  }
  // A sliver that may turn over (below: sliver_floor > 0) counts with its signed measure:
  // turned over, it is an overlap of its neighbours, which the signed sum takes back, and
  // the volume stays affine in each node's offset (|measure| kinks at the flip, which held
  // the Newton step of the two-material balance off its target: share errors 3%).
  std::vector<double> sliver_floor(touched.size(), 0.0);
  const auto volume = [&] {
    auto v = fixed;
    for (std::size_t t = 0; t < touched.size(); ++t) {
      const auto e = touched[t];
      const double measure = simplex_measure<Dim>(positions(nodes, mesh.elements.nodes[e]));
      v[bucket_of(mesh.elements.material[e], buckets)] += sliver_floor[t] > 0.0 ? measure : std::abs(measure);
    }
    return v;
  };
  // Each element bounds the offsets of its moved nodes (below) and pins them if it turns
  // over anyway. A flat sliver inside the mesh (remesh.hpp, "Slivers") may turn over, but
  // only so far that it stays a sliver (measure down to -its sliver floor, the quality
  // bound times the regular simplex on its longest edge): its measure is a rounding of the
  // volume, the scheme leaves it out of its assembly, and held at its first flip, as the
  // other elements are, it would hold the free surface still (the 3D dam break: 49 of 56
  // surface nodes held, the correction stopped at 15% of what the rebuild added). Not a
  // sliver with a node of a material interface, which the balance moves: it holds its
  // nodes as before (the 3D stirred slide of test_submerged_volume drifts 2.4e-4 so, 4.7e-4
  // with its slivers turned over).
  std::vector<double> measure_before(touched.size());
  for (std::size_t k = 0; k < touched.size(); ++k) {
    const auto p = positions(nodes, mesh.elements.nodes[touched[k]]);
    measure_before[k] = simplex_measure<Dim>(p);
    const auto& ids = mesh.elements.nodes[touched[k]];
    const bool on_interface = std::any_of(ids.begin(), ids.end(), [&](std::int32_t i) {
      const auto j = slot[static_cast<std::size_t>(i)];
      return j >= 0 && moved.groups.group[static_cast<std::size_t>(j)] >= buckets;
    });
    if (!on_interface && is_flat_sliver<Dim>(p)) sliver_floor[k] = sliver_quality * regular_measure_on_longest_edge<Dim>(p);
  }
  std::vector<char> pinned(count, 0);
  const auto pin_flipped = [&] {
    bool any = false;
    for (std::size_t k = 0; k < touched.size(); ++k) {
      const auto& ids = mesh.elements.nodes[touched[k]];
      const bool sliver = sliver_floor[k] > 0.0;
      if (!sliver && !(measure_before[k] > 0.0)) continue;
      if (simplex_measure<Dim>(positions(nodes, ids)) > (sliver ? -2.0 * sliver_floor[k] : 0.0)) continue;
      for (const auto i : ids) {
        const auto j = slot[static_cast<std::size_t>(i)];
        if (j < 0 || pinned[static_cast<std::size_t>(j)]) continue;
        pinned[static_cast<std::size_t>(j)] = 1;
        any = true;
      }
    }
    return any;
  };
  // Each node's admissible offsets: along its direction the measure of an element is affine
  // in the node's offset, so the offset that would flatten an element is known; a node may
  // go half way there (the others moving at once make the pinning above the safety net), or
  // in a sliver to its floor on the other side.
  std::vector<double> lowest(count), highest(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double limit = max_offset * nodes.h[static_cast<std::size_t>(moved.groups.node[k])];
    lowest[k] = -limit;
    highest[k] = limit;
  }
  for (std::size_t t = 0; t < touched.size(); ++t) {
    const double loss = sliver_floor[t] > 0.0 ? measure_before[t] + sliver_floor[t] : 0.5 * measure_before[t];
    if (!(loss > 0.0)) continue;
    const auto& ids = mesh.elements.nodes[touched[t]];
    const auto p = positions(nodes, ids);
    for (int v = 0; v <= Dim; ++v) {
      const auto k = slot[static_cast<std::size_t>(ids[static_cast<std::size_t>(v)])];
      if (k < 0) continue;
      auto q = p;
      q[static_cast<std::size_t>(v)] = add(q[static_cast<std::size_t>(v)], moved.direction[static_cast<std::size_t>(k)]);
      const double rate = simplex_measure<Dim>(q) - measure_before[t];  // per unit offset
      if (rate < 0.0) highest[static_cast<std::size_t>(k)] = std::min(highest[static_cast<std::size_t>(k)], loss / -rate);
      if (rate > 0.0) lowest[static_cast<std::size_t>(k)] = std::max(lowest[static_cast<std::size_t>(k)], -loss / rate);
    }
  }
  const auto at_wall = wall_bounds(mesh, walls, moved, lowest, highest);
  double target_total = 0.0;
  for (const double v : target) target_total += v;
  std::vector<double> offset(count, 0.0);  // per node, the total so far
  std::vector<Vec<Dim>> start(count);
  for (std::size_t k = 0; k < count; ++k) start[k] = nodes.x[static_cast<std::size_t>(moved.groups.node[k])];
  stats.wall_contacts = 0;
  // A node that reached its wall bound is pinned there: the other nodes of its group carry
  // its share of the correction (leaving the volume short instead cost the Fritz flume's
  // water 1% of drift, cases/fritz-2d at RES=ci).
  const auto pin_at_walls = [&] {
    for (std::size_t k = 0; k < count; ++k) {
      if (pinned[k] || !at_wall.reached(k, offset[k])) continue;
      pinned[k] = 1;
      ++stats.wall_contacts;
    }
  };
  for (int iteration = 0; iteration < 6; ++iteration) {
    const auto current = volume();
    std::vector<double> error(buckets, 0.0);
    bool converged = true;
    for (std::size_t b = 0; b < buckets; ++b) {
      error[b] = current[b] - target[b];
      if (std::abs(error[b]) > 1e-12 * target_total) converged = false;
    }
    if (converged) break;
    const auto step = newton_step(mesh, moved, pinned, slot, touched, sliver_floor, error, target);
    const auto move = [&](bool commit) {
      for (std::size_t k = 0; k < count; ++k) {
        const auto i = static_cast<std::size_t>(moved.groups.node[k]);
        // Bounded per node: a remesh that changed the volume by more than a thin layer
        // (a splash landing) is corrected only up to that layer.
        const double total = pinned[k] ? offset[k] : std::clamp(offset[k] + step[moved.groups.group[k]], lowest[k], highest[k]);
        nodes.x[i] = add(start[k], scale(moved.direction[k], commit ? total : offset[k]));
      }
    };
    move(true);
    bool flipped = false;
    for (int round = 0; round < 4; ++round) {
      if (!pin_flipped()) break;
      move(false);  // back to the last good offsets, then again without the pinned nodes
      move(true);
      flipped = round == 3;
    }
    if (flipped) {
      move(false);
      break;
    }
    for (std::size_t k = 0; k < count; ++k) {
      const auto i = static_cast<std::size_t>(moved.groups.node[k]);
      offset[k] = dot(sub(nodes.x[i], start[k]), moved.direction[k]);
    }
    pin_at_walls();
  }
  stats.surface_nodes_moved = stats.interface_nodes_moved = 0;
  stats.max_surface_offset = stats.max_interface_offset = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double relative = std::abs(offset[k]) / nodes.h[static_cast<std::size_t>(moved.groups.node[k])];
    if (moved.groups.group[k] < buckets) {
      ++stats.surface_nodes_moved;
      stats.max_surface_offset = std::max(stats.max_surface_offset, relative);
    } else {
      ++stats.interface_nodes_moved;
      stats.max_interface_offset = std::max(stats.max_interface_offset, relative);
    }
  }
}

}  // namespace

template <int Dim>
RemeshStats remesh(ParticleMesh<Dim>& mesh, const RemeshSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  RemeshStats stats;
  const std::size_t buckets = material_buckets(mesh);
  PreviousMesh<Dim> previous = previous_mesh(mesh, buckets);
  // Before the nodes change: what the step moved between the materials of the mesh handed in.
  const bool interfaces = settings.balance_materials && !previous.elements.empty();
  const std::vector<double> transfer = interfaces ? step_transfer(mesh, buckets) : std::vector<double>{};
  WetWalls wet = settings.wall_contact_distance > 0.0 ? wet_walls(mesh) : WetWalls{};
  // The previous mesh's domain, before the node management renumbers its nodes (remesh.hpp, "Walls").
  const PreviousDomain<Dim> domain = settings.wall_touch_distance > 0.0 ? PreviousDomain<Dim>(mesh) : PreviousDomain<Dim>{};
  // The input mesh's wall faces, indexed once for the insertion and the volume correction.
  const WallContact<Dim> walls(mesh.walls);
  // Every node's number in the mesh handed in (ParticleMesh::previous_node), through the
  // node management's and the duplicates' renumberings; -1 for inserted nodes.
  std::vector<std::int32_t> origin(mesh.nodes.size());
  for (std::size_t i = 0; i < origin.size(); ++i) origin[i] = static_cast<std::int32_t>(i);
  const auto follow = [&](const std::vector<std::int32_t>& new_index) {
    if (new_index.empty()) return;
    std::vector<std::int32_t> next(mesh.nodes.size(), no_index);
    for (std::size_t i = 0; i < new_index.size() && i < origin.size(); ++i)
      if (new_index[i] >= 0) next[static_cast<std::size_t>(new_index[i])] = origin[i];
    origin = std::move(next);
  };
  if (settings.manage_nodes) {
    const auto new_index = manage_nodes<Dim>(mesh, mesh.nodes, walls, settings, stats);
    renumber_previous(previous, new_index);
    wet.renumber(new_index, mesh.nodes.size());
    follow(new_index);
  }
  Triangulation<Dim> t;
  build<Dim>(t, mesh.nodes);
  stats.seconds_delaunay = seconds_since(start);
  const auto new_index = drop_duplicates<Dim>(t, mesh.nodes, stats);
  renumber_previous(previous, new_index);
  wet.renumber(new_index, mesh.nodes.size());
  follow(new_index);
  mesh.previous_node = std::move(origin);
  // The cell handles in iteration order (CGAL's container has no random access), for the
  // loops on the threads.
  std::vector<typename Cgal<Dim>::Cell> cells;
  cells.reserve(Cgal<Dim>::cell_count(t));
  for (auto c : Cgal<Dim>::cells(t)) cells.push_back(c);
  filter_cells<Dim>(t, cells, mesh.nodes, wet, domain, mesh.previous_node, settings, stats);
  extract<Dim>(t, cells, mesh, stats);
  std::vector<double> uncovered(buckets, 0.0);
  if (!previous.elements.empty()) uncovered = transfer_materials(mesh, previous, buckets, stats);
  const auto sum = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x;
    return s;
  };
  const std::vector<double> rebuilt = volume_per_bucket(mesh, buckets);
  stats.volume_rebuilt = stats.volume_after = sum(rebuilt);
  if (previous.valid) stats.volume_before = sum(previous.volume);
  // The first remesh of a mesh the remesher did not build (nodes only, or prep's part
  // elements: no boundary faces) has no previous Delaunay domain to keep. With
  // RemeshSettings::initial_volume it is corrected to that volume (remesh.hpp, "Volume");
  // without, the free surface is not moved: the Delaunay domain of the nodes, with the
  // wedges where a free surface meets a wall, is the PFEM domain from then on (giving those
  // wedges' volume back to a lake whose walls are all wet shifts its level: measured 1.2 m
  // on the 60 m Tujunga lake before the wetting rule). The material interfaces are balanced
  // on every remesh (the first one included: prep's interface is not a Delaunay one); where
  // the free surface is not corrected, the new domain goes to the material the vote gave it.
  const bool first_build = !previous.built_by_remesher;
  if (first_build && settings.conserve_volume && !settings.initial_volume.empty()) {
    auto target = volume_per_bucket(mesh, buckets);
    for (std::size_t b = 0; b + 1 < buckets && b < settings.initial_volume.size(); ++b) target[b] = settings.initial_volume[b];
    restore_volume(mesh, walls, target, true, interfaces, settings.first_surface_offset, stats);
  } else if (previous.valid) {
    const bool free_surface = settings.conserve_volume && !first_build;
    if (free_surface || interfaces) {
      auto target = previous.volume;
      for (std::size_t b = 0; b < buckets; ++b) {
        if (!free_surface) target[b] += uncovered[b];
        if (!transfer.empty()) target[b] -= transfer[b];
        // An absolute target replaces the previous mesh's (remesh.hpp, reference_volume).
        if (free_surface && b + 1 < buckets && b < settings.reference_volume.size() && settings.reference_volume[b] > 0.0)
          target[b] = settings.reference_volume[b];
      }
      restore_volume(mesh, walls, target, free_surface, interfaces, settings.max_surface_offset, stats);
    }
  }
  const std::vector<double> after = volume_per_bucket(mesh, buckets);
  stats.volume_after = sum(after);
  stats.rebuild_volume_per_material.assign(buckets, 0.0);
  stats.correction_volume_per_material.assign(buckets, 0.0);
  for (std::size_t b = 0; b < buckets; ++b) {
    if (previous.valid && b < previous.volume.size()) stats.rebuild_volume_per_material[b] = rebuilt[b] - previous.volume[b];
    stats.correction_volume_per_material[b] = after[b] - rebuilt[b];
  }
  std::size_t slivers = 0;
#pragma omp parallel for schedule(static) reduction(+ : slivers)
  for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(mesh.elements.size()); ++e)
    slivers += is_flat_sliver<Dim>(positions(mesh.nodes, mesh.elements.nodes[static_cast<std::size_t>(e)])) ? 1 : 0;
  stats.slivers = slivers;
  stats.seconds_total = seconds_since(start);
  return stats;
}

template <int Dim>
std::size_t bare_delaunay(const Nodes<Dim>& nodes) {
  Triangulation<Dim> t;
  build<Dim>(t, nodes);
  return Cgal<Dim>::cell_count(t);
}

template RemeshStats remesh<2>(ParticleMesh<2>&, const RemeshSettings&);
template RemeshStats remesh<3>(ParticleMesh<3>&, const RemeshSettings&);
template std::size_t bare_delaunay<2>(const Nodes<2>&);
template std::size_t bare_delaunay<3>(const Nodes<3>&);

}  // namespace slidewave::solver
