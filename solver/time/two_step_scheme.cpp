#include "solver/time/two_step_scheme.hpp"

#include "solver/fem/element_geometry.hpp"
#include "solver/fem/fluid_element.hpp"
#include "solver/materials/pore_pressure.hpp"
#include "solver/mesh/geometry.hpp"
#include "solver/mesh/wall_contact.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace slidewave::solver {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A boundary face's corners and its outward unit normal (away from its element's node off
// the face); returns the face's measure, <= 0 for a degenerate face.
template <int Dim>
double boundary_face_normal(const ParticleMesh<Dim>& mesh, std::size_t f, std::array<Vec<Dim>, Dim>& face, Vec<Dim>& normal) {
  const auto& nodes = mesh.nodes;
  const auto& face_nodes = mesh.boundary.nodes[f];
  for (int a = 0; a < Dim; ++a) face[a] = nodes.x[static_cast<std::size_t>(face_nodes[a])];
  Vec<Dim> opposite{};
  for (auto node : mesh.elements.nodes[static_cast<std::size_t>(mesh.boundary.element[f])])
    if (std::find(face_nodes.begin(), face_nodes.end(), node) == face_nodes.end()) opposite = nodes.x[static_cast<std::size_t>(node)];
  return fem::face_measure_and_normal<Dim>(face, opposite, normal);
}

// How a node's velocity is constrained (see the header: projection P). `slaved`: a free-slip
// node of a lid, whose velocity is prescribed from the fluid around it (set_mesh). `contact`:
// a fluid node whose path of the step reached a wall face, its velocity towards the wall
// prescribed for the rest of the step (stop_at_walls), the rest free.
enum class Constraint : std::uint8_t { free, fixed, normal, slaved, contact };

}  // namespace

template <int Dim>
struct TwoStepScheme<Dim>::Workspace {
  static constexpr int npe = Dim + 1;
  static constexpr int m = npe * Dim;

  std::vector<std::int32_t> active_index;            // node -> active number, -1 if in no element
  std::vector<std::int32_t> active_nodes;            // active number -> node
  std::vector<std::array<std::int32_t, npe>> local;  // elements in active numbering
  std::vector<std::uint8_t> on_basal;                // element's rigid nodes of a basal group
  std::vector<Vec<Dim>> basal_normal;                // unit mean of those nodes' normals
  std::vector<double> pore_pressure;                 // p_w of each element (materials/pore_pressure.hpp)
  PorePressureWorkspace<Dim> pore_work;              // its column index, reused between assemblies
  std::vector<Constraint> constraint;                // per node
  // The normal of P per node: the rigid nodes' (Nodes::normal), a contact node's wall face's.
  std::vector<Vec<Dim>> constraint_normal;
  std::vector<std::int32_t> contact_nodes;           // stopped at a wall in this step (stop_at_walls)
  std::vector<std::uint8_t> newly_stopped;           // per active node, stop_at_walls' flags of one call
  std::vector<std::int32_t> contact_faces;           // open faces closed in this step (close_contact_faces)
  // Slaved slip nodes and, for each, the fluid nodes of its elements (CSR).
  std::vector<std::int32_t> slaved_nodes, slaved_offsets, slaved_fluid;
  std::vector<std::uint8_t> open_face;  // per boundary face: gets the free-surface condition
  // The wall faces of the mesh (ParticleMesh::walls), for the faces that face a wall
  // (close_wall_gaps); built when the mesh's wall faces change (once per run).
  std::unique_ptr<WallContact<Dim>> walls;
  std::size_t wall_face_count = 0;
  linalg::AssemblyPattern<npe> momentum_pattern, pressure_pattern;
  linalg::SparseMatrix K, H;
  std::unique_ptr<linalg::LinearSolver> momentum_solver, pressure_solver;
  bool momentum_analyzed = false, pressure_analyzed = false;

  // By slot (AssemblyPattern::slot), in the order the element loops and the gathers run.
  std::vector<double> element_R, element_mass, element_H, element_F;
  std::vector<double> element_tau, element_volume;
  // By slot (AssemblyPattern::slot): each element's geometry and the moduli of its momentum
  // matrix, from which the gather computes K's entries (momentum_strip; K's element matrices
  // are not stored). geometry_ok: compute_geometry succeeded (the geometry is zero if not).
  std::vector<fem::SimplexGeometry<Dim>> element_geometry;
  std::vector<std::array<double, 2>> element_moduli;  // lambda, mu (fem::momentum_entry)
  std::vector<std::uint8_t> geometry_ok, element_projected;  // projected: has a constrained node
  // element_geometry is that of the present positions: the pressure assembly computed it and
  // no position moved since (update_positions clears it), so the next momentum assembly, on
  // the same positions, reads it instead of computing it again.
  bool geometry_current = false;
  std::vector<Vec<Dim>> node_velocity;      // continuity_velocity of the iterate (assemble_pressure)
  std::vector<Vec<Dim>> node_acceleration;  // continuity_acceleration of the iterate (assemble_pressure)
  linalg::Vector R, dv, F, p, node_mass;
  std::vector<std::uint8_t> excluded;                // flat sliver left out of the assembly (settings)
  // element_viscosity_ holds this step's previous Picard iterate (relaxation, materials/).
  bool viscosity_from_this_step = false;
  int viscosity_updates = 0;  // Picard updates of mu_bar in this step
  std::vector<linalg::Vector> history_f, history_g;  // Anderson acceleration, newest first
};

template <int Dim>
TwoStepScheme<Dim>::TwoStepScheme(MaterialTable materials, SchemeSettings<Dim> settings)
    : materials_(std::move(materials)), settings_(settings), work_(std::make_unique<Workspace>()) {}

template <int Dim>
TwoStepScheme<Dim>::~TwoStepScheme() = default;

// A boundary face of free-slip nodes only, two of them on facing walls (normals opposed):
// it spans the channel between two side walls, so it is no wall face but a lid over the
// fluid, in the air. The alpha shape keeps such lids where a channel is about two elements
// wide and the surface drops below the walls' nodes at the still-water line (rzadkiewicz-3d
// at h = 10 cm: the flume is 2 h wide). Taken for a wall, the lid closed the water, which
// then went into tension under it as it dropped (-1.3 to -1.9 kPa at the lid's nodes, the
// nodes below it not on the free surface); so it gets the free-surface condition.
template <int Dim>
static bool spans_facing_walls(const Nodes<Dim>& nodes, const std::array<std::int32_t, Dim>& face) {
  for (auto node : face)
    if (nodes.kind[static_cast<std::size_t>(node)] != NodeKind::rigid_slip) return false;
  for (int a = 0; a < Dim; ++a)
    for (int b = a + 1; b < Dim; ++b)
      if (dot(nodes.normal[static_cast<std::size_t>(face[a])], nodes.normal[static_cast<std::size_t>(face[b])]) < -0.5)
        return true;
  return false;
}

// Free-slip nodes of a lid: solved from their own momentum they ran away along the walls,
// their mass the lumped share of thin elements of wall nodes and one or two fluid nodes, with
// nothing to hold them (rzadkiewicz-3d at h = 10 cm: 18 m/s tangential by 0.46 s, the water
// next to them dragged to 20 m/s). The velocity of a free-slip wall is the fluid's at the
// wall: such a node is prescribed (like a no-slip node) the tangential part of the mean
// velocity of the fluid nodes of its elements at the step start (prescribe_slaved_velocities).
// Not every slip node at a free surface: prescribed from the previous step, a node at the
// wall of a yield-stress material at rest keeps it moving (the lag feeds the viscous drag
// back): bingham-slump's height at the wall fell from 0.039 to 0.028 m when they all were.
template <int Dim, typename Workspace>
static void slave_lid_nodes(const ParticleMesh<Dim>& mesh, Workspace& w) {
  const auto& nodes = mesh.nodes;
  w.slaved_nodes.clear();
  w.slaved_offsets.assign(1, 0);
  w.slaved_fluid.clear();
  w.open_face.assign(mesh.boundary.free_surface.begin(), mesh.boundary.free_surface.end());
  const bool surface_known = nodes.free_surface.size() == nodes.size() && mesh.boundary.size() > 0;
  if (!surface_known) return;
  std::vector<char> on_lid(nodes.size(), 0);
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    const auto& face = mesh.boundary.nodes[f];
    if (!spans_facing_walls<Dim>(nodes, face)) continue;
    w.open_face[f] = 1;
    for (auto node : face) on_lid[static_cast<std::size_t>(node)] = 1;
  }
  std::vector<std::vector<std::int32_t>> fluid_around(nodes.size());
  for (const auto& element : mesh.elements.nodes) {
    for (auto node : element) {
      const auto i = static_cast<std::size_t>(node);
      if (!on_lid[i]) continue;
      for (auto other : element)
        if (nodes.kind[static_cast<std::size_t>(other)] == NodeKind::fluid) fluid_around[i].push_back(other);
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!on_lid[i] || fluid_around[i].empty()) continue;
    auto& around = fluid_around[i];
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    w.constraint[i] = Constraint::slaved;
    w.slaved_nodes.push_back(static_cast<std::int32_t>(i));
    w.slaved_fluid.insert(w.slaved_fluid.end(), around.begin(), around.end());
    w.slaved_offsets.push_back(static_cast<std::int32_t>(w.slaved_fluid.size()));
  }
}

// A boundary face that joins fluid nodes to wall nodes and faces the wall is no free surface
// but the fluid's contact with the wall. The remesher's alpha shape drops the element between
// them where the wall's nodes are coarser than the fluid's, or where a Delaunay element cuts
// through a bend of the wall (the Tujunga demo: terrain nodes at 120 m under 60 m of water
// and rock), and the opening it leaves is bounded by the wall, not by air. Given the
// free-surface condition, such a face pulls the pressure of its nodes, hydrostatic under the
// lake and the slide, towards zero, and the FIC penalty (2 tau/h_n)(p - p_s) drains the fluid
// through it at every step (fluid_element.hpp: the sum of the continuity rows is the volume
// rate). Measured over the Tujunga demo with an audit of that sum: the steps took 26 % of the
// water and rock together, 19 points of it through faces with wall nodes whose outward normal
// points into the wall, 6.5 through the faces of fluid nodes only; the remeshes gave it back by
// filling the openings again. Such a face gets no free-surface condition here (the
// pressure equation's natural condition, that of a wall). It faces the wall when
//   - its outward normal points into the wall at its wall nodes: their normals, signed away
//     from their elements (prep's normals point away from the fluid only where it touched them
//     in prep's mesh), or
//   - the segment from its centroid along its outward normal, one face diameter long, crosses
//     a wall face (ParticleMesh::walls): an opening in front of a wall the face does not lean on.
// The faces of a contact line, from a surface node to the dry wall above the water, face the
// air and keep the condition. The remesher still counts the closed faces as free surface (its
// volume correction and node flags): measured, closing them there too made the steps lose more
// (Tujunga demo, the steps water -12.2 % against -7.7 % with the normals alone).
template <int Dim, typename Workspace>
static void close_wall_gaps(const ParticleMesh<Dim>& mesh, Workspace& w) {
  if (mesh.walls.size() > 0 && (!w.walls || w.wall_face_count != mesh.walls.size())) {
    w.walls = std::make_unique<WallContact<Dim>>(mesh.walls);
    w.wall_face_count = mesh.walls.size();
  }
  const auto& nodes = mesh.nodes;
  std::vector<double> fluid_side;  // per wall node: > 0 when its elements lie along its normal
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    if (!w.open_face[f]) continue;
    const auto& face_nodes = mesh.boundary.nodes[f];
    bool rigid = false, fluid = false;
    for (auto node : face_nodes) (nodes.kind[static_cast<std::size_t>(node)] == NodeKind::fluid ? fluid : rigid) = true;
    if (!rigid || !fluid) continue;
    if (fluid_side.empty()) {
      fluid_side.assign(nodes.size(), 0.0);
      for (const auto& element : mesh.elements.nodes) {
        Vec<Dim> centre{};
        for (auto node : element) centre = add(centre, scale(nodes.x[static_cast<std::size_t>(node)], 1.0 / (Dim + 1)));
        for (auto node : element) {
          const auto i = static_cast<std::size_t>(node);
          if (nodes.kind[i] != NodeKind::fluid) fluid_side[i] += dot(sub(centre, nodes.x[i]), nodes.normal[i]);
        }
      }
    }
    std::array<Vec<Dim>, Dim> face;
    Vec<Dim> normal;
    if (!(boundary_face_normal<Dim>(mesh, f, face, normal) > 0.0)) continue;
    Vec<Dim> centre{}, into_wall{};
    for (int a = 0; a < Dim; ++a) {
      const auto i = static_cast<std::size_t>(face_nodes[a]);
      centre = add(centre, scale(face[a], 1.0 / Dim));
      if (nodes.kind[i] != NodeKind::fluid) into_wall = add(into_wall, scale(nodes.normal[i], fluid_side[i] > 0.0 ? -1.0 : 1.0));
    }
    if (dot(normal, into_wall) > 0.0) {
      w.open_face[f] = 0;
      continue;
    }
    if (!w.walls || mesh.walls.size() == 0) continue;
    double diameter = 0.0;
    for (int a = 0; a < Dim; ++a)
      for (int b = a + 1; b < Dim; ++b) diameter = std::max(diameter, distance(face[a], face[b]));
    if (w.walls->admissible_length(centre, normal, diameter, 0.0) < diameter) w.open_face[f] = 0;
  }
}

template <typename T>
static void free_vector(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

// Measured on the 3D column of bench/solver at 11k nodes with iterative solvers: the heap
// peaked at 159 MB against 122 MB steady, because assign() on a grown element count
// allocates the new element_K (37 MB) while the old one is alive.
template <int Dim>
void TwoStepScheme<Dim>::release_mesh_storage() {
  auto& w = *work_;
  for (auto* v : {&w.element_R, &w.element_mass, &w.element_H, &w.element_F, &w.element_tau, &w.element_volume})
    free_vector(*v);
  free_vector(w.element_geometry);
  free_vector(w.element_moduli);
  free_vector(w.geometry_ok);
  free_vector(w.element_projected);
  w.geometry_current = false;
  free_vector(w.node_velocity);
  free_vector(w.node_acceleration);
  free_vector(w.excluded);
  free_vector(w.local);
  free_vector(w.on_basal);
  free_vector(w.newly_stopped);
  free_vector(w.basal_normal);
  free_vector(w.pore_pressure);
  w.pore_work.release();
  w.momentum_pattern = {};
  w.pressure_pattern = {};
  linalg::SparseMatrix().swap(w.K);
  linalg::SparseMatrix().swap(w.H);
  if (w.momentum_solver) w.momentum_solver->release();
  if (w.pressure_solver) w.pressure_solver->release();
  w.momentum_analyzed = w.pressure_analyzed = false;
}

template <int Dim>
void TwoStepScheme<Dim>::set_mesh(ParticleMesh<Dim>& mesh) {
  auto& w = *work_;
  release_mesh_storage();
  auto& nodes = mesh.nodes;
  const std::size_t n = nodes.size();
  const std::size_t ne = mesh.elements.size();

  w.active_index.assign(n, -1);
  w.active_nodes.clear();
  for (const auto& element : mesh.elements.nodes)
    for (auto node : element) w.active_index[static_cast<std::size_t>(node)] = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (w.active_index[i] == 0) {
      w.active_index[i] = static_cast<std::int32_t>(w.active_nodes.size());
      w.active_nodes.push_back(static_cast<std::int32_t>(i));
    }
  w.local.resize(ne);
  w.on_basal.assign(ne, 0);
  w.basal_normal.assign(ne, Vec<Dim>{});
  const bool materials_given = mesh.elements.material.size() == ne;
  mesh.elements.material.resize(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    std::array<int, Dim + 1> node_materials;
    for (int a = 0; a < Dim + 1; ++a) {
      const auto node = static_cast<std::size_t>(mesh.elements.nodes[e][a]);
      w.local[e][a] = w.active_index[node];
      node_materials[a] = nodes.kind[node] == NodeKind::fluid ? nodes.material[node] : -1;
      if (nodes.kind[node] != NodeKind::fluid && is_basal_group(materials_, nodes.group[node])) {
        ++w.on_basal[e];
        w.basal_normal[e] = add(w.basal_normal[e], nodes.normal[node]);
      }
    }
    const double length = norm(w.basal_normal[e]);
    for (auto& component : w.basal_normal[e]) component = length > 0.0 ? component / length : 0.0;
    // The remesher assigns materials (also to the wall wedges it keeps under water, which
    // have no fluid node to vote); meshes from elsewhere get the same rule here.
    if (!materials_given) {
      const int material = element_material(materials_, node_materials);
      mesh.elements.material[e] = material < 0 ? 0 : material;
    } else if (mesh.elements.material[e] < 0) {
      mesh.elements.material[e] = 0;
    }
  }
  w.constraint.assign(n, Constraint::free);
  w.constraint_normal = nodes.normal;
  w.contact_nodes.clear();
  w.contact_faces.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes.kind[i] == NodeKind::rigid_noslip) w.constraint[i] = Constraint::fixed;
    if (nodes.kind[i] == NodeKind::rigid_slip) w.constraint[i] = Constraint::normal;
  }
  slave_lid_nodes(mesh, w);
  close_wall_gaps(mesh, w);

  const int n_active = static_cast<int>(w.active_nodes.size());
  // Element values stored by node (AssemblyPattern::slot: sorted by smallest node).
  w.pressure_pattern.build(n_active, 1, w.local, static_cast<int>(std::max<std::size_t>(ne, 1)));
  w.momentum_pattern.build(w.pressure_pattern, Dim);  // the same connectivity, Dim unknowns per node
  w.K = w.momentum_pattern.make_matrix();
  w.H = w.pressure_pattern.make_matrix();
  if (!w.momentum_solver) {
    auto momentum_settings = settings_.momentum_solver;
    momentum_settings.block = Dim;  // velocity components per node (AMG aggregates nodes)
    w.momentum_solver = linalg::make_linear_solver(momentum_settings);
  }
  if (!w.pressure_solver) w.pressure_solver = linalg::make_linear_solver(settings_.pressure_solver);
  w.momentum_analyzed = w.pressure_analyzed = false;
  w.viscosity_from_this_step = false;

  w.element_R.assign(ne * Workspace::m, 0.0);
  w.element_mass.assign(ne, 0.0);
  w.element_H.assign(ne * linalg::upper_size(Workspace::npe), 0.0);
  w.element_F.assign(ne * Workspace::npe, 0.0);
  w.element_tau.assign(ne, 0.0);
  w.element_volume.assign(ne, 0.0);
  w.element_geometry.assign(ne, fem::SimplexGeometry<Dim>{});
  w.element_moduli.assign(ne, std::array<double, 2>{});
  w.geometry_ok.assign(ne, 0);
  w.element_projected.assign(ne, 0);
  w.geometry_current = false;
  mark_excluded_slivers(mesh);
  element_viscosity_.assign(ne, 0.0);
  nodal_mass_.assign(n, 0.0);
  w.node_velocity.assign(n, Vec<Dim>{});
  w.node_acceleration.assign(n, Vec<Dim>{});
}

// The flat slivers the assembly leaves out (SchemeSettings::exclude_slivers): every sliver,
// except where one of its nodes is in no other element (that node would have no equation).
template <int Dim>
void TwoStepScheme<Dim>::mark_excluded_slivers(const ParticleMesh<Dim>& mesh) {
  auto& w = *work_;
  const std::size_t ne = mesh.elements.size();
  w.excluded.assign(ne, 0);
  excluded_slivers_ = 0;
  if (!settings_.exclude_slivers) return;
  std::vector<std::uint8_t> sliver(ne, 0);
  std::vector<int> assembled(mesh.nodes.size(), 0);  // elements of the node that are no sliver
  for (std::size_t e = 0; e < ne; ++e) {
    std::array<Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = mesh.nodes.x[static_cast<std::size_t>(mesh.elements.nodes[e][a])];
    sliver[e] = is_flat_sliver<Dim>(x) ? 1 : 0;
    if (!sliver[e])
      for (auto node : mesh.elements.nodes[e]) ++assembled[static_cast<std::size_t>(node)];
  }
  for (std::size_t e = 0; e < ne; ++e) {
    if (!sliver[e]) continue;
    const auto& element = mesh.elements.nodes[e];
    if (std::any_of(element.begin(), element.end(), [&](std::int32_t i) { return assembled[static_cast<std::size_t>(i)] == 0; })) {
      for (auto node : element) ++assembled[static_cast<std::size_t>(node)];
      continue;
    }
    w.excluded[e] = 1;
    ++excluded_slivers_;
  }
}

// Projection of a node's velocity space: P = I (free), 0 (fixed), I - n n^T (normal).
template <int Dim>
static fem::Tensor<Dim> projector(Constraint c, const Vec<Dim>& normal) {
  fem::Tensor<Dim> P{};
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) {
      if (c == Constraint::free) P[i][j] = i == j ? 1.0 : 0.0;  // slaved: prescribed, P = 0
      else if (c == Constraint::normal || c == Constraint::contact) P[i][j] = (i == j ? 1.0 : 0.0) - normal[i] * normal[j];
      else P[i][j] = 0.0;
    }
  return P;
}

// Constrained nodes of an element: K_ab <- P_a K_ab P_b, R_a <- P_a R_a (header), on every
// block of an element that has one (momentum_strip), on none of the others.
template <int Dim>
static bool has_constrained_node(const std::array<std::int32_t, Dim + 1>& element, const std::vector<Constraint>& constraint) {
  return std::any_of(element.begin(), element.end(),
                     [&](std::int32_t node) { return constraint[static_cast<std::size_t>(node)] != Constraint::free; });
}

template <int Dim>
static void project_residual(const std::array<std::int32_t, Dim + 1>& element, const std::vector<Constraint>& constraint,
                             const std::vector<Vec<Dim>>& normal, double* Re) {
  for (int a = 0; a < Dim + 1; ++a) {
    const auto node = static_cast<std::size_t>(element[a]);
    const auto P = projector<Dim>(constraint[node], normal[node]);
    Vec<Dim> ra;
    for (int i = 0; i < Dim; ++i) {
      ra[i] = 0.0;
      for (int k = 0; k < Dim; ++k) ra[i] += P[i][k] * Re[a * Dim + k];
    }
    for (int i = 0; i < Dim; ++i) Re[a * Dim + i] = ra[i];
  }
}

// P_a of one node (projector) and which of its forms it has: the projection of a block
// with an identity or a zero side has fewer terms (momentum_strip).
template <int Dim>
struct NodeProjector {
  enum class Kind : std::uint8_t { identity, zero, general } kind = Kind::identity;
  fem::Tensor<Dim> P{};
};

template <int Dim>
static NodeProjector<Dim> node_projector(Constraint c, const Vec<Dim>& normal) {
  using Kind = typename NodeProjector<Dim>::Kind;
  const Kind kind = c == Constraint::free                                 ? Kind::identity
                    : c == Constraint::normal || c == Constraint::contact ? Kind::general
                                                                          : Kind::zero;
  return NodeProjector<Dim>{kind, projector<Dim>(c, normal)};
}

// (P_a F P_b)_ij = sum_k sum_l P_a[i][k] F(k, l) P_b[l][j], summed in this order as
// project_constraints did (main before session 9). The terms an identity or zero side makes
// zero are left out: every sum of the gather starts from +0 and never is -0 (exact
// cancellation rounds to +0), so adding a zero term changes no bit.
template <int Dim, typename Block>
static double projected_entry(const NodeProjector<Dim>& pa, int i, const NodeProjector<Dim>& pb, int j, const Block& F) {
  using Kind = typename NodeProjector<Dim>::Kind;
  if (pa.kind == Kind::zero || pb.kind == Kind::zero) return 0.0;
  if (pa.kind == Kind::identity && pb.kind == Kind::identity) return F(i, j);
  double sum = 0.0;
  if (pa.kind == Kind::identity) {
    for (int l = 0; l < Dim; ++l) sum += F(i, l) * pb.P[l][j];
  } else if (pb.kind == Kind::identity) {
    for (int k = 0; k < Dim; ++k) sum += pa.P[i][k] * F(k, j);
  } else {
    for (int k = 0; k < Dim; ++k)
      for (int l = 0; l < Dim; ++l) sum += pa.P[i][k] * F(k, l) * pb.P[l][j];
  }
  return sum;
}

// The rows of local node la of an element's momentum matrix (AssemblyPattern::gather_strips),
// computed from its geometry and moduli as the gather goes: out[(i (Dim+1) + b) Dim + j] =
// K(la, i; b, j). Each entry is the one of the upper triangle that the stored element matrix
// held (fem::momentum_element; below the diagonal its mirror, with the products in that
// entry's order), and for an element with a constrained node (P: its nodes' projectors) its
// projection P_a K_ab P_b: bitwise the gather of the stored, projected element matrices.
template <int Dim>
static void momentum_strip(const fem::SimplexGeometry<Dim>& g, const std::array<double, 2>& moduli,
                           const std::array<NodeProjector<Dim>, Dim + 1>* P, int la, double* out) {
  constexpr int npe = Dim + 1;
  const double lambda = moduli[0], mu = moduli[1];
  const auto& G = g.gradient;
  std::array<Vec<Dim>, npe> lambda_gradient;
  for (int a = 0; a < npe; ++a)
    for (int d = 0; d < Dim; ++d) lambda_gradient[a][d] = lambda * G[a][d];
  for (int b = 0; b < npe; ++b) {
    const double grad_dot = fem::gradient_dot<Dim>(g, la, b);
    double* block = out + b * Dim;  // row i at block + i npe Dim
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j < Dim; ++j) {
        // (la, i; b, j) or its mirror (b, j; la, i) is the upper-triangle entry; the mu
        // part's product commutes, the lambda part is taken in the upper entry's order.
        const bool upper = b > la || (b == la && j >= i);
        const double lambda_product = upper ? lambda_gradient[la][i] * G[b][j] : lambda_gradient[b][j] * G[la][i];
        block[i * npe * Dim + j] = fem::momentum_entry<Dim>(g, lambda_product, mu, la, i, b, j, grad_dot);
      }
  }
  if (!P) return;
  const auto& projector = *P;
  for (int b = 0; b < npe; ++b) {
    double* block = out + b * Dim;
    double F[Dim][Dim];  // F[k][l] = K(la, k; b, l), unprojected
    for (int k = 0; k < Dim; ++k)
      for (int l = 0; l < Dim; ++l) F[k][l] = block[k * npe * Dim + l];
    const auto forward = [&](int k, int l) { return F[k][l]; };   // the block (la, b)
    const auto mirrored = [&](int k, int l) { return F[l][k]; };  // the block (b, la)
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j < Dim; ++j)
        block[i * npe * Dim + j] = la * Dim + i <= b * Dim + j ? projected_entry<Dim>(projector[la], i, projector[b], j, forward)
                                                              : projected_entry<Dim>(projector[b], j, projector[la], i, mirrored);
  }
}

// What an excluded sliver keeps (SchemeSettings::exclude_slivers): its pressure-velocity
// coupling, in both equations, through its face vectors f_a = V grad N_a (signed V, so the
// mesh's orientation, positive as the remesher builds it; fem::face_vectors). Momentum: the
// pressure force p_mean f_a on each node (G p); continuity: the rate of its volume,
// -1/(Dim+1) dV/dt on each node's row, over the step as for every element (fluid_element.hpp,
// "volume rate"; to first order sum_b f_b . v_b, D v with D = G^T). Both are finite however flat
// it is, and they are what closes its neighbours' faces: left out, a pressure field with
// rho g as its gradient no longer balanced gravity node by node (the 3D column at rest of
// cases/hydrostatic-3d moved at 18 mm/s after 1 s, 3e-5 m/s before the exclusion), and with
// the force but not the volume rate (G without G^T) the 3D dam break's front ran 13.7%
// ahead. Its lumped mass stays too (assemble_momentum, signed V): the weight its share of a
// hydrostatic pressure's force balances (without it the column moved at 0.43 mm/s). Its
// terms of order face area^2 / V stay out (viscous and bulk stiffness, deviatoric stress,
// the tau-Laplacian with its body-force partner, for which hydrostatics is exact element by
// element), and so does its compressibility, of order V.
template <int Dim>
static void sliver_pressure_force(const std::array<Vec<Dim>, Dim + 1>& x, const std::array<double, Dim + 1>& p,
                                  double* residual) {
  const auto f = fem::face_vectors<Dim>(x);
  double p_mean = 0.0;
  for (double value : p) p_mean += value / (Dim + 1);
  for (int a = 0; a < Dim + 1; ++a)
    for (int i = 0; i < Dim; ++i) residual[a * Dim + i] = p_mean * f[a][i];
}

template <int Dim>
static void sliver_volume_rate(const std::array<Vec<Dim>, Dim + 1>& x, const std::array<Vec<Dim>, Dim + 1>& x_old, double dt,
                               double* rhs) {
  const double rate = (fem::signed_volume<Dim>(x) - fem::signed_volume<Dim>(x_old)) / dt;
  for (int a = 0; a < Dim + 1; ++a) rhs[a] = -rate / (Dim + 1);
}

template <int Dim>
bool TwoStepScheme<Dim>::assemble_momentum(const ParticleMesh<Dim>& mesh, double dt) {
  auto& w = *work_;
  const auto& nodes = mesh.nodes;
  constexpr int npe = Workspace::npe;
  constexpr int m = Workspace::m;
  const int ne = static_cast<int>(mesh.elements.size());
  const double theta = settings_.theta;
  const bool geometry_current = w.geometry_current;
  bool all_ok = true;

  // The pore fluid's pressure over each element of a submerged permeable slide, from the
  // pressures of the previous solve (those of the yield stress below).
  if (has_pore_fluid(materials_)) pore_pressures<Dim>(mesh, materials_, settings_.gravity, w.pore_work, w.pore_pressure);
#pragma omp parallel for schedule(static) reduction(&& : all_ok)
  for (int s = 0; s < ne; ++s) {  // in storage order (AssemblyPattern::slot)
    const int e = w.momentum_pattern.element_at(s);
    const auto& element = mesh.elements.nodes[e];
    std::array<Vec<Dim>, npe> x, v;
    std::array<double, npe> p;
    for (int a = 0; a < npe; ++a) {
      const auto node = static_cast<std::size_t>(element[a]);
      x[a] = nodes.x[node];
      v[a] = nodes.v[node];
      p[a] = nodes.p[node];
    }
    fem::SimplexGeometry<Dim>& g = w.element_geometry[s];
    double* Re = w.element_R.data() + static_cast<std::size_t>(s) * m;
    const bool excluded = w.excluded[e] != 0;
    w.element_projected[s] = has_constrained_node<Dim>(element, w.constraint) ? 1 : 0;
    if (!geometry_current) {
      w.geometry_ok[s] = !excluded && fem::compute_geometry<Dim>(x, g) ? 1 : 0;
      if (!w.geometry_ok[s]) g = fem::SimplexGeometry<Dim>{};  // K's entries of the element: zero
    }
    if (!w.geometry_ok[s]) {
      all_ok = all_ok && excluded;
      w.element_moduli[s] = {0.0, 0.0};
      std::fill(Re, Re + m, 0.0);
      w.element_mass[s] = 0.0;
      if (!excluded) continue;
      sliver_pressure_force<Dim>(x, p, Re);
      // Its lumped mass with the signed volume: the weight that its share of a hydrostatic
      // pressure's force balances (see sliver_pressure_force); a rounding of the node's mass.
      const double density = materials_.materials[static_cast<std::size_t>(mesh.elements.material[e])].density;
      w.element_mass[s] = density * fem::signed_volume<Dim>(x) / npe;
      if (w.element_projected[s]) project_residual<Dim>(element, w.constraint, w.constraint_normal, Re);
      continue;
    }
    const Material& material = materials_.materials[static_cast<std::size_t>(mesh.elements.material[e])];
    const auto L = fem::velocity_gradient<Dim>(g, v);
    double p_mean = 0.0;
    for (double value : p) p_mean += value / npe;
    ViscosityContext context;
    context.equivalent_strain_rate = fem::equivalent_strain_rate<Dim>(L);
    context.on_basal_boundary = w.on_basal[e] != 0;
    // The failure surface is a plane of weakness in the element, not a weak element
    // (materials/material.hpp): its strength acts on the shear resolved on that plane.
    if (context.on_basal_boundary && w.basal_normal[e] != Vec<Dim>{})
      context.basal_shear_rate = plane_shear_rate<Dim>(L, w.basal_normal[e]);
    context.pressure = context.on_basal_boundary ? basal_yield_pressure(p) : yield_pressure(materials_, p);
    // A submerged permeable slide: friction on the effective pressure (materials/pore_pressure.hpp).
    if (material.pore_fluid >= 0) context.pressure = std::max(0.0, context.pressure - w.pore_pressure[e]);
    // Picard on mu_bar (strain rate of this iterate, pressure of the previous solve),
    // optionally under-relaxed in log space, and frozen after the table's
    // viscosity_update_iterations (materials/material.hpp).
    double mu = element_viscosity_[e];
    if (w.viscosity_updates < materials_.viscosity_update_iterations) {
      mu = apparent_viscosity(material, context);
      if (w.viscosity_from_this_step) mu = relaxed_viscosity(materials_, element_viscosity_[e], mu);
      element_viscosity_[e] = mu;
    }
    const double k = settings_.bulk_tangent_wavenumber / g.size;
    const double tau = fem::stabilization_tau(stabilization_viscosity(materials_, material, mu), g.size, material.density, dt);
    const double compressibility = (1.0 + tau * material.density / dt) / (material.bulk_modulus * theta * dt);
    const double bulk_tangent = 1.0 / (compressibility + tau * k * k);
    w.element_moduli[s] = {fem::momentum_lambda(mu, bulk_tangent), mu};
    fem::momentum_residual<Dim>(g, L, p_mean, mu, Re);
    w.element_mass[s] = material.density * g.volume / npe;
    if (w.element_projected[s]) project_residual<Dim>(element, w.constraint, w.constraint_normal, Re);
  }

  // K's entries from the elements' geometry and moduli, each row's sums in element order
  // (sparse_pattern.hpp): bitwise the gather of the stored element matrices, without their
  // 78 doubles per tetrahedron written and read back four times.
  w.momentum_pattern.template gather_strips<Dim>(w.K, [&](int s, int la, double* out) {
    if (!w.element_projected[s]) return momentum_strip<Dim>(w.element_geometry[s], w.element_moduli[s], nullptr, la, out);
    std::array<NodeProjector<Dim>, npe> P;
    const auto& element = mesh.elements.nodes[w.momentum_pattern.element_at(s)];
    for (int a = 0; a < npe; ++a) {
      const auto node = static_cast<std::size_t>(element[a]);
      P[a] = node_projector<Dim>(w.constraint[node], w.constraint_normal[node]);
    }
    momentum_strip<Dim>(w.element_geometry[s], w.element_moduli[s], &P, la, out);
  });

  w.viscosity_from_this_step = true;
  ++w.viscosity_updates;
  // Deterministic scatter and nodal masses (element order, sparse_pattern.hpp), then the
  // nodal lumped-mass terms.
  w.momentum_pattern.scatter(w.element_R, w.R);
  w.momentum_pattern.sum_over_elements(w.element_mass, w.node_mass);
  const int n_active = static_cast<int>(w.active_nodes.size());
  std::fill(nodal_mass_.begin(), nodal_mass_.end(), 0.0);
  double* values = w.K.valuePtr();
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n_active; ++k) {
    const auto node = static_cast<std::size_t>(w.active_nodes[k]);
    const double mass = w.node_mass[k];
    nodal_mass_[node] = mass;
    const auto P = projector<Dim>(w.constraint[node], w.constraint_normal[node]);
    Vec<Dim> inertia_and_weight;
    for (int i = 0; i < Dim; ++i) {
      const double acceleration = (nodes.v[node][i] - nodes.v_old[node][i]) / (theta * dt) -
                                  (1.0 - theta) / theta * nodes.a[node][i];
      inertia_and_weight[i] = mass * (settings_.gravity[i] - acceleration);
    }
    for (int i = 0; i < Dim; ++i) {
      double projected = 0.0;
      for (int j = 0; j < Dim; ++j) projected += P[i][j] * inertia_and_weight[j];
      w.R[k * Dim + i] += projected;
      // The inertia term m/(theta dt) I is added on all components: on the constrained
      // ones it is the diagonal that keeps K~ nonsingular (header).
      const double diagonal = mass > 0.0 ? mass / (theta * dt) : 1.0;
      values[w.momentum_pattern.position(k, i, k, i)] += diagonal;
    }
  }
  return all_ok;
}

// The velocity a node contributes to the continuity equation. Rigid nodes do not move
// (header), so the volume of their elements changes only through the fluid nodes; a
// free-slip node's tangential velocity (which the momentum equation needs, to let the
// fluid slide) must not count as a volume change there, or the pressure sees a
// divergence that the geometry never has (measured: a spurious -20 kPa suction at the
// corner of the dam break). So slip nodes give only their normal velocity.
template <int Dim>
static Vec<Dim> continuity_velocity(const Nodes<Dim>& nodes, Constraint constraint, std::size_t node) {
  if (constraint != Constraint::normal && constraint != Constraint::slaved) return nodes.v[node];
  const auto& n = nodes.normal[node];
  double normal_speed = 0.0;
  for (int d = 0; d < Dim; ++d) normal_speed += nodes.v[node][d] * n[d];
  Vec<Dim> v;
  for (int d = 0; d < Dim; ++d) v[d] = normal_speed * n[d];
  return v;
}

// The acceleration a node contributes to the continuity's momentum residual (a_h of
// fem/pressure_element): the theta-scheme's of the momentum step, from the velocity the
// continuity sees (continuity_velocity), so that the interior term cancels the lagged
// pressure's share of div v (fluid_element.hpp). A fixed wall node has none; a slip node
// only the change of its (prescribed) normal velocity.
template <int Dim>
static Vec<Dim> continuity_acceleration(const Nodes<Dim>& nodes, Constraint constraint, std::size_t node, double theta,
                                        double dt) {
  Vec<Dim> a{};
  if (constraint == Constraint::fixed) return a;
  const Vec<Dim> v = continuity_velocity(nodes, constraint, node);
  Vec<Dim> v_old = nodes.v_old[node], a_old = nodes.a[node];
  if (constraint == Constraint::normal || constraint == Constraint::slaved) {
    const auto& n = nodes.normal[node];
    const double vn = dot(v_old, n), an = dot(a_old, n);
    for (int d = 0; d < Dim; ++d) {
      v_old[d] = vn * n[d];
      a_old[d] = an * n[d];
    }
  }
  for (int d = 0; d < Dim; ++d) a[d] = (v[d] - v_old[d]) / (theta * dt) - (1.0 - theta) / theta * a_old[d];
  return a;
}

template <int Dim>
bool TwoStepScheme<Dim>::assemble_pressure(const ParticleMesh<Dim>& mesh, double dt) {
  auto& w = *work_;
  const auto& nodes = mesh.nodes;
  constexpr int npe = Workspace::npe;
  constexpr int packed = linalg::upper_size(npe);
  const int ne = static_cast<int>(mesh.elements.size());
  const double theta = settings_.theta;
  bool all_ok = true;

  // Once per node, not once per element a node is in (6 in 2D, about 24 in 3D).
  const int node_count = static_cast<int>(nodes.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < node_count; ++i) {
    const auto node = static_cast<std::size_t>(i);
    w.node_velocity[node] = continuity_velocity(nodes, w.constraint[node], node);
    w.node_acceleration[node] = continuity_acceleration(nodes, w.constraint[node], node, theta, dt);
  }

#pragma omp parallel for schedule(static) reduction(&& : all_ok)
  for (int s = 0; s < ne; ++s) {  // in storage order (AssemblyPattern::slot)
    const int e = w.pressure_pattern.element_at(s);
    const auto& element = mesh.elements.nodes[e];
    std::array<Vec<Dim>, npe> x, x_old, v;
    std::array<double, npe> p_old, p_rate;
    Vec<Dim> acceleration{};  // element mean of the nodal accelerations
    for (int a = 0; a < npe; ++a) {
      const auto node = static_cast<std::size_t>(element[a]);
      x[a] = nodes.x[node];
      x_old[a] = nodes.x_old[node];
      v[a] = w.node_velocity[node];
      for (int d = 0; d < Dim; ++d) acceleration[d] += w.node_acceleration[node][d] / npe;
      p_old[a] = nodes.p_old[node];
      p_rate[a] = nodes.p_rate[node];
    }
    double* He = w.element_H.data() + static_cast<std::size_t>(s) * packed;
    double* Fe = w.element_F.data() + static_cast<std::size_t>(s) * npe;
    // Kept for the next momentum assembly, on these positions (Workspace::geometry_current).
    fem::SimplexGeometry<Dim>& g = w.element_geometry[s];
    const bool excluded = w.excluded[e] != 0;
    w.geometry_ok[s] = !excluded && fem::compute_geometry<Dim>(x, g) ? 1 : 0;
    if (!w.geometry_ok[s]) {
      g = fem::SimplexGeometry<Dim>{};
      all_ok = all_ok && excluded;
      std::fill(He, He + packed, 0.0);
      std::fill(Fe, Fe + npe, 0.0);
      w.element_tau[s] = 0.0;
      w.element_volume[s] = 0.0;  // its free-surface faces are skipped too
      if (excluded) sliver_volume_rate<Dim>(x, x_old, dt, Fe);
      continue;
    }
    const Material& material = materials_.materials[static_cast<std::size_t>(mesh.elements.material[e])];
    const double mu_tau = stabilization_viscosity(materials_, material, element_viscosity_[e]);
    fem::PressureElementInput in;
    in.density = material.density;
    in.bulk_modulus = material.bulk_modulus;
    in.tau = fem::stabilization_tau(mu_tau, g.size, material.density, dt);
    in.dt = dt;
    // The step's volume change (fluid_element.hpp, "volume rate"), with the element's present
    // orientation: meshes from elsewhere than the remesher (the lattice columns of the tests)
    // may have either, and a flipped sign there made the 3D column at rest run away.
    const double signed_volume = fem::signed_volume<Dim>(x);
    const double orientation = signed_volume < 0.0 ? -1.0 : 1.0;
    in.volume_rate = orientation * (signed_volume - fem::signed_volume<Dim>(x_old)) / dt;
    w.element_tau[s] = in.tau;
    w.element_volume[s] = g.volume;
    fem::pressure_element<Dim>(g, in, settings_.gravity, acceleration, p_old, p_rate, He, Fe);
  }
  w.geometry_current = true;

  w.pressure_pattern.scatter(w.element_H, w.H);
  w.pressure_pattern.scatter(w.element_F, w.F);

  // Free-surface faces (few; serial, in face order).
  double* values = w.H.valuePtr();
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    if (!w.open_face[f]) continue;
    const int e = mesh.boundary.element[f];
    const int s = w.pressure_pattern.slot(e);
    if (w.element_volume[s] <= 0.0) continue;
    const auto& face_nodes = mesh.boundary.nodes[f];
    std::array<Vec<Dim>, Dim> face;
    Vec<Dim> normal;
    const double measure = boundary_face_normal<Dim>(mesh, f, face, normal);
    if (!(measure > 0.0)) continue;
    // The element's velocity gradient as the element loop had it (its geometry and velocities).
    std::array<Vec<Dim>, Dim + 1> v;
    for (int a = 0; a < Dim + 1; ++a) v[a] = w.node_velocity[static_cast<std::size_t>(mesh.elements.nodes[e][a])];
    const auto L = fem::velocity_gradient<Dim>(w.element_geometry[s], v);
    double d_n = 0.0;
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j < Dim; ++j) d_n += normal[i] * 0.5 * (L[i][j] + L[j][i]) * normal[j];
    // The traction-free pressure 2 mu d_n with the capped (stabilization) viscosity: with the
    // full mu_bar of a yield-stress material at rest this explicit term feeds back into
    // the velocity with a gain above 1 and the iteration diverges (materials/material.hpp).
    const Material& material = materials_.materials[static_cast<std::size_t>(mesh.elements.material[e])];
    const double surface_pressure = 2.0 * stabilization_viscosity(materials_, material, element_viscosity_[e]) * d_n;
    double diagonal[Dim], rhs[Dim];
    fem::free_surface_face<Dim>(measure, w.element_volume[s], w.element_tau[s], surface_pressure, diagonal, rhs);
    for (int a = 0; a < Dim; ++a) {
      const int row = w.active_index[static_cast<std::size_t>(face_nodes[a])];
      values[w.pressure_pattern.position(row, 0, row, 0)] += diagonal[a];
      w.F[row] += rhs[a];
    }
  }
  return all_ok;
}

template <int Dim>
void TwoStepScheme<Dim>::update_positions(ParticleMesh<Dim>& mesh, double dt) const {
  auto& nodes = mesh.nodes;
  work_->geometry_current = false;  // the elements' geometry is that of the old positions
  const double theta = settings_.theta;
  const int n = static_cast<int>(nodes.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (nodes.kind[i] != NodeKind::fluid) continue;
    for (int d = 0; d < Dim; ++d)
      nodes.x[i][d] = nodes.x_old[i][d] + dt * ((1.0 - theta) * nodes.v_old[i][d] + theta * nodes.v[i][d]);
  }
}

// Anderson acceleration (type II, depth m) of the fixed point v = G(v): with f_k = G(v_k)
// - v_k and the differences of the last m f's and G's, gamma minimizes |f_k - dF gamma|
// and v_{k+1} = G(v_k) - dG gamma. Depth 0 is the plain iteration v_{k+1} = G(v_k).
template <int Dim>
linalg::Vector TwoStepScheme<Dim>::accelerate(const linalg::Vector& v, const linalg::Vector& f, int iteration) {
  auto& w = *work_;
  linalg::Vector g = v + f;
  const int depth = settings_.acceleration_depth;
  if (depth <= 0) return g;
  if (iteration == 1) {
    w.history_f.clear();
    w.history_g.clear();
  }
  linalg::Vector result = g;
  if (!w.history_f.empty()) {
    const int m = static_cast<int>(w.history_f.size());
    Eigen::MatrixXd dF(f.size(), m), dG(f.size(), m);
    for (int j = 0; j < m; ++j) {
      dF.col(j) = f - w.history_f[static_cast<std::size_t>(j)];
      dG.col(j) = g - w.history_g[static_cast<std::size_t>(j)];
    }
    Eigen::MatrixXd normal = dF.transpose() * dF;
    normal.diagonal().array() += 1.0e-12 * std::max(normal.diagonal().maxCoeff(), 1.0e-300);
    const Eigen::VectorXd gamma = normal.ldlt().solve(dF.transpose() * f);
    if (gamma.allFinite()) result = g - dG * gamma;
  }
  w.history_f.insert(w.history_f.begin(), f);
  w.history_g.insert(w.history_g.begin(), g);
  if (static_cast<int>(w.history_f.size()) > depth) {
    w.history_f.pop_back();
    w.history_g.pop_back();
  }
  return result;
}

// Slaved slip nodes (slave_lid_nodes): their normal velocity as it was, their
// tangential velocity the mean of the fluid nodes of their elements at the step start, so
// it never exceeds the fluid's around them.
template <int Dim>
void TwoStepScheme<Dim>::prescribe_slaved_velocities(ParticleMesh<Dim>& mesh) const {
  const auto& w = *work_;
  auto& nodes = mesh.nodes;
  for (std::size_t s = 0; s < w.slaved_nodes.size(); ++s) {
    const auto node = static_cast<std::size_t>(w.slaved_nodes[s]);
    const auto begin = static_cast<std::size_t>(w.slaved_offsets[s]), end = static_cast<std::size_t>(w.slaved_offsets[s + 1]);
    Vec<Dim> mean{};
    for (std::size_t k = begin; k < end; ++k)
      for (int d = 0; d < Dim; ++d) mean[d] += nodes.v_old[static_cast<std::size_t>(w.slaved_fluid[k])][d] / static_cast<double>(end - begin);
    const auto& n = nodes.normal[node];
    const double own_normal = dot(nodes.v_old[node], n), mean_normal = dot(mean, n);
    for (int d = 0; d < Dim; ++d) nodes.v[node][d] = mean[d] + (own_normal - mean_normal) * n[d];
  }
}

// The relative residual of K's solve at a nonlinear iteration (adaptive_momentum_tolerance):
// the increment's error, about that times |dv|, need only stay a tenth of what the stop
// test allows, 0.1 e_v max(|v|, v_floor), so it is that over the last increment |dv_prev|
// (the next one is smaller while the iteration contracts), never tighter than the solver's
// own tolerance nor looser than max_adaptive_tolerance. The first iteration keeps the
// solver's.
template <int Dim>
double TwoStepScheme<Dim>::momentum_tolerance(int iteration, double previous_increment, double previous_scale) const {
  const double base = settings_.momentum_solver.tolerance;
  if (iteration == 1 || !(previous_increment > 0.0)) return base;
  const double wanted = 0.1 * settings_.velocity_tolerance * previous_scale / previous_increment;
  return std::clamp(wanted, base, std::max(base, settings_.max_adaptive_tolerance));
}

// Contact within the step. A fluid node whose path of the step, x_old -> x, reaches a wall
// face (ParticleMesh::walls) is stopped there inside the nonlinear iteration, not only after
// the step: its velocity towards the face is prescribed so that the path ends `clearance` h off
// it (WallContact::clearance, as the driver's contact pass puts a node back), its tangential
// velocity stays free, and the continuity, which sees its whole velocity, makes the rest of
// the fluid take the volume the wall holds back. Where no element joins the node to the wall
// (the alpha shape's opening between 60 m water and 120 m terrain, faces that close_wall_gaps
// keeps out of the free-surface condition, or a surface node running up a flank) nothing else
// in the step knows the wall is there: the node went through it and the driver's contact pass
// (PfemSimulation::step) put it back after the step, taking away the volume of its elements
// beyond the face, which the step had conserved. Once stopped, a node stays stopped for the
// step (no release: the active set only grows, so the iteration cannot cycle); the contact pass
// stays for what this misses (a node driven into a corner between two faces). Returns the
// number of nodes stopped by this call.
template <int Dim>
std::size_t TwoStepScheme<Dim>::stop_at_walls(ParticleMesh<Dim>& mesh, double dt) {
  auto& w = *work_;
  if (!settings_.stop_at_walls || !w.walls || w.walls->empty()) return 0;
  auto& nodes = mesh.nodes;
  const double theta = settings_.theta;
  const double clearance = w.walls->clearance;
  const std::size_t first = w.contact_nodes.size();
  const int n_active = static_cast<int>(w.active_nodes.size());
  auto& stopped = w.newly_stopped;  // kept across calls: this runs at every nonlinear iteration
  stopped.assign(static_cast<std::size_t>(n_active), 0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n_active; ++k) {
    const auto i = static_cast<std::size_t>(w.active_nodes[static_cast<std::size_t>(k)]);
    if (nodes.kind[i] != NodeKind::fluid || w.constraint[i] != Constraint::free) continue;
    Vec<Dim> normal;
    double start_distance = 0.0;
    if (!w.walls->first_crossing(nodes.x_old[i], nodes.x[i], normal, start_distance)) continue;
    double lift = std::min(clearance * nodes.h[i], start_distance);
    if (!(lift > 0.0)) lift = 0.5 * start_distance;  // a node without h
    // x = x_old + dt ((1 - theta) v_old + theta v): the normal speed that ends the path at `lift`.
    const double target = ((lift - start_distance) / dt - (1.0 - theta) * dot(nodes.v_old[i], normal)) / theta;
    nodes.v[i] = add(nodes.v[i], scale(normal, target - dot(nodes.v[i], normal)));
    for (int d = 0; d < Dim; ++d)
      nodes.x[i][d] = nodes.x_old[i][d] + dt * ((1.0 - theta) * nodes.v_old[i][d] + theta * nodes.v[i][d]);
    w.constraint_normal[i] = normal;
    stopped[static_cast<std::size_t>(k)] = 1;
  }
  for (int k = 0; k < n_active; ++k) {
    if (!stopped[static_cast<std::size_t>(k)]) continue;
    const auto i = w.active_nodes[static_cast<std::size_t>(k)];
    w.constraint[static_cast<std::size_t>(i)] = Constraint::contact;
    w.contact_nodes.push_back(i);
  }
  const std::size_t count = w.contact_nodes.size() - first;
  if (count > 0) close_contact_faces(mesh);
  return count;
}

// A boundary face with a stopped node whose outward normal points into the wall there (the
// wall faces' normals at its stopped nodes) is the fluid's contact with the wall, no free
// surface: close_wall_gaps's rule for the faces joining fluid to wall nodes, for the step.
// With the free-surface condition the impact's pressure at the stopped nodes drained the
// fluid through them (test_wall_stop, a block into a vertical wall: in 3D -6.7 % of its volume
// over the 3 steps against -1.3 % with them closed; in 2D the 6 steps did not converge).
template <int Dim>
void TwoStepScheme<Dim>::close_contact_faces(const ParticleMesh<Dim>& mesh) {
  auto& w = *work_;
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    if (!w.open_face[f]) continue;
    Vec<Dim> into_wall{};
    bool at_wall = false;
    for (const auto node : mesh.boundary.nodes[f]) {
      const auto i = static_cast<std::size_t>(node);
      if (w.constraint[i] != Constraint::contact) continue;
      at_wall = true;
      into_wall = sub(into_wall, w.constraint_normal[i]);
    }
    if (!at_wall) continue;
    std::array<Vec<Dim>, Dim> face;
    Vec<Dim> normal;
    if (!(boundary_face_normal<Dim>(mesh, f, face, normal) > 0.0) || !(dot(normal, into_wall) > 0.0)) continue;
    w.open_face[f] = 0;
    w.contact_faces.push_back(static_cast<std::int32_t>(f));
  }
}

// The contacts of the last attempt at a step are not this one's (a cut-back restarts it).
template <int Dim>
void TwoStepScheme<Dim>::release_contacts(const ParticleMesh<Dim>& mesh) {
  auto& w = *work_;
  for (const auto node : w.contact_nodes) {
    const auto i = static_cast<std::size_t>(node);
    w.constraint[i] = Constraint::free;
    w.constraint_normal[i] = mesh.nodes.normal[i];
  }
  w.contact_nodes.clear();
  for (const auto f : w.contact_faces) w.open_face[static_cast<std::size_t>(f)] = 1;
  w.contact_faces.clear();
}

template <int Dim>
StepStatistics TwoStepScheme<Dim>::solve_step(ParticleMesh<Dim>& mesh, double dt) {
  auto& w = *work_;
  auto& nodes = mesh.nodes;
  StepStatistics stats;
  const int n_active = static_cast<int>(w.active_nodes.size());
  const double theta = settings_.theta;

  w.viscosity_from_this_step = false;
  w.viscosity_updates = 0;
  release_contacts(mesh);
  bool refactorize = false;  // the constraints changed since K was factorized (stop_at_walls)
  // Predictor: the velocity of the step start (rigid nodes: their prescribed value).
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes.v[i] = nodes.v_old[i];
    nodes.p[i] = nodes.p_old[i];
  }
  prescribe_slaved_velocities(mesh);
  update_positions(mesh, dt);

  // Scales for the relative errors when the fluid is (nearly) at rest: the velocity
  // gravity gives in one step, and the hydrostatic pressure over one element.
  double g_norm = 0.0, rho_max = 0.0, h_min = 0.0;
  for (int d = 0; d < Dim; ++d) g_norm += settings_.gravity[d] * settings_.gravity[d];
  g_norm = std::sqrt(g_norm);
  for (const auto& material : materials_.materials) rho_max = std::max(rho_max, material.density);
  h_min = 1.0e300;
  for (int k = 0; k < n_active; ++k) {
    const double h = nodes.h.empty() ? 0.0 : nodes.h[static_cast<std::size_t>(w.active_nodes[k])];
    if (h > 0.0) h_min = std::min(h_min, h);
  }
  if (h_min == 1.0e300) h_min = 1.0e-2;
  const double v_floor = std::sqrt(static_cast<double>(std::max(n_active, 1)) * Dim) * std::max(g_norm * dt, 1.0e-12);
  const double p_floor = std::sqrt(static_cast<double>(std::max(n_active, 1))) * std::max(rho_max * g_norm * h_min, 1.0e-6);

  w.p.resize(n_active);
  for (int k = 0; k < n_active; ++k) w.p[k] = nodes.p[static_cast<std::size_t>(w.active_nodes[k])];
  w.dv.setZero(n_active * Dim);
  double previous_increment = 0.0, previous_scale = 0.0;  // |dv| and the e_v scale of the last iteration

  for (int iteration = 1; iteration <= settings_.max_iterations; ++iteration) {
    stats.iterations = iteration;
    auto start = Clock::now();
    const bool momentum_ok = assemble_momentum(mesh, dt);
    stats.assembly_seconds += seconds_since(start);
    if (!momentum_ok) stats.inverted_element = true;

    start = Clock::now();
    if (!w.momentum_analyzed) {
      w.momentum_solver->analyze(w.K);
      w.momentum_analyzed = true;
      stats.momentum_analyze_seconds += seconds_since(start);
    }
    // Refactorize K every iteration, or only at the first one of the step (the residual
    // is always the current one, so the fixed point is the same; see the header).
    if (iteration == 1 || settings_.refactorize_momentum_every_iteration || refactorize) {
      refactorize = false;
      const auto factorize_start = Clock::now();
      w.momentum_solver->factorize(w.K);
      stats.momentum_factorize_seconds += seconds_since(factorize_start);
    }
    if (settings_.adaptive_momentum_tolerance)
      w.momentum_solver->set_tolerance(momentum_tolerance(iteration, previous_increment, previous_scale));
    w.dv.setZero();
    const auto momentum = w.momentum_solver->solve(w.R, w.dv);
    previous_increment = w.dv.norm();
    stats.momentum_solver_iterations += momentum.iterations;
    stats.momentum_solve_seconds += seconds_since(start);

    // Fixed-point map of the staggered iteration: G(v^k) = v^k + dv. Anderson
    // acceleration (header) mixes the last few G's into the next iterate.
    linalg::Vector current(n_active * Dim);
    for (int k = 0; k < n_active; ++k)
      for (int d = 0; d < Dim; ++d) current[k * Dim + d] = nodes.v[static_cast<std::size_t>(w.active_nodes[k])][d];
    const linalg::Vector next = accelerate(current, w.dv, iteration);
    double dv_norm2 = 0.0, v_norm2 = 0.0;
    for (int k = 0; k < n_active; ++k) {
      const auto node = static_cast<std::size_t>(w.active_nodes[k]);
      for (int d = 0; d < Dim; ++d) {
        const double change = next[k * Dim + d] - nodes.v[node][d];
        nodes.v[node][d] = next[k * Dim + d];
        dv_norm2 += change * change;
        v_norm2 += nodes.v[node][d] * nodes.v[node][d];
      }
    }
    update_positions(mesh, dt);
    // New contacts change the fixed-point map: Anderson's history (of the map without them)
    // is dropped, K is factorized again with their projection, and the step is not accepted
    // before a momentum solve has seen them.
    const bool new_contacts = stop_at_walls(mesh, dt) > 0;
    if (new_contacts) {
      w.history_f.clear();
      w.history_g.clear();
      refactorize = true;
    }

    start = Clock::now();
    const bool pressure_ok = assemble_pressure(mesh, dt);
    stats.assembly_seconds += seconds_since(start);
    if (!pressure_ok) stats.inverted_element = true;
    start = Clock::now();
    if (!w.pressure_analyzed) {
      w.pressure_solver->analyze(w.H);
      w.pressure_analyzed = true;
      stats.pressure_analyze_seconds += seconds_since(start);
    }
    const auto factorize_start = Clock::now();
    w.pressure_solver->factorize(w.H);
    stats.pressure_factorize_seconds += seconds_since(factorize_start);
    linalg::Vector p_new = w.p;
    const auto pressure = w.pressure_solver->solve(w.F, p_new);
    stats.pressure_solver_iterations += pressure.iterations;
    stats.pressure_solve_seconds += seconds_since(start);

    const double dp_norm = (p_new - w.p).norm();
    const double p_norm = p_new.norm();
    w.p = p_new;
    for (int k = 0; k < n_active; ++k) nodes.p[static_cast<std::size_t>(w.active_nodes[k])] = w.p[k];

    previous_scale = std::max(std::sqrt(v_norm2), v_floor);
    stats.velocity_error = std::sqrt(dv_norm2) / previous_scale;
    stats.pressure_error = dp_norm / std::max(p_norm, p_floor);
    stats.finite = std::isfinite(stats.velocity_error) && std::isfinite(stats.pressure_error) &&
                   momentum.success && pressure.success;
    if (!stats.finite) return stats;
    if (!new_contacts && stats.velocity_error <= settings_.velocity_tolerance &&
        stats.pressure_error <= settings_.pressure_tolerance) {
      stats.converged = true;
      break;
    }
    if (iteration == settings_.max_iterations) {
      const double loose = settings_.acceptance_factor;
      stats.converged = stats.velocity_error <= loose * settings_.velocity_tolerance &&
                        stats.pressure_error <= loose * settings_.pressure_tolerance;
      stats.loosely_converged = stats.converged;
    }
  }

  // End of step: acceleration and pressure rate for the next one; ballistic free nodes.
  const int n = static_cast<int>(nodes.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const bool fluid = nodes.kind[i] == NodeKind::fluid;
    if (w.active_index[i] < 0) {
      if (!fluid) continue;
      for (int d = 0; d < Dim; ++d) {
        nodes.v[i][d] = nodes.v_old[i][d] + dt * settings_.gravity[d];
        nodes.x[i][d] = nodes.x_old[i][d] + dt * 0.5 * (nodes.v_old[i][d] + nodes.v[i][d]);
        nodes.a[i][d] = settings_.gravity[d];
      }
      nodes.p[i] = 0.0;
      nodes.p_rate[i] = 0.0;
      continue;
    }
    nodes.p_rate[i] = (nodes.p[i] - nodes.p_old[i]) / dt;
    if (!fluid) continue;
    for (int d = 0; d < Dim; ++d)
      nodes.a[i][d] = (nodes.v[i][d] - nodes.v_old[i][d]) / (theta * dt) - (1.0 - theta) / theta * nodes.a[i][d];
  }
  // A stopped node ends the step at the wall: what it keeps of its motion into the wall goes,
  // as in the driver's contact pass (a perfectly inelastic contact), from the velocity and
  // the acceleration history alike.
  for (const auto node : w.contact_nodes) {
    const auto i = static_cast<std::size_t>(node);
    const auto& normal = w.constraint_normal[i];
    const double into_wall = dot(nodes.v[i], normal), accelerating_into = dot(nodes.a[i], normal);
    if (into_wall < 0.0) nodes.v[i] = sub(nodes.v[i], scale(normal, into_wall));
    if (accelerating_into < 0.0) nodes.a[i] = sub(nodes.a[i], scale(normal, accelerating_into));
  }
  stats.wall_contacts = w.contact_nodes.size();
  return stats;
}

template class TwoStepScheme<2>;
template class TwoStepScheme<3>;

}  // namespace slidewave::solver
