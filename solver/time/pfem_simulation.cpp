#include "solver/time/pfem_simulation.hpp"

#include "solver/fem/element_geometry.hpp"
#include "solver/fem/mesh_topology.hpp"
#include "solver/time/remesh_momentum.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace slidewave::solver {

template <int Dim>
void ensure_node_fields(Nodes<Dim>& nodes) {
  const std::size_t n = nodes.x.size();
  nodes.v.resize(n, Vec<Dim>{});
  nodes.v_old.resize(n, Vec<Dim>{});
  nodes.x_old.resize(n, Vec<Dim>{});
  nodes.normal.resize(n, Vec<Dim>{});
  nodes.a.resize(n, Vec<Dim>{});
  nodes.p.resize(n, 0.0);
  nodes.p_old.resize(n, 0.0);
  nodes.p_rate.resize(n, 0.0);
  nodes.kind.resize(n, NodeKind::fluid);
  nodes.group.resize(n, BoundaryGroup::none);
  nodes.material.resize(n, 0);
  nodes.free_surface.resize(n, 0);
  nodes.isolated.resize(n, 0);
  nodes.h.resize(n, 0.0);
}

template <int Dim>
PfemSimulation<Dim>::PfemSimulation(ParticleMesh<Dim> mesh, MaterialTable materials, SchemeSettings<Dim> scheme,
                                    TimeSettings time, Remesher remesher)
    : mesh_(std::move(mesh)),
      scheme_(std::move(materials), scheme),
      settings_(time),
      remesher_(std::move(remesher)),
      wall_contact_(mesh_.walls) {
  if (settings_.threads > 0) omp_set_num_threads(settings_.threads);
  dt_ = settings_.dt;
  escaped_volume_.assign(std::max<std::size_t>(scheme_.materials().materials.size(), 1), 0.0);
  ensure_node_fields(mesh_.nodes);
  if (!remesher_) prepare_mesh();
}

// Node sizes h (where the mesh gives none: the mean size of the node's elements),
// boundary faces if missing, and the scheme's numbering and patterns.
template <int Dim>
void PfemSimulation<Dim>::prepare_mesh() {
  ensure_node_fields(mesh_.nodes);
  auto& nodes = mesh_.nodes;
  if (mesh_.boundary.size() == 0 || mesh_.boundary.free_surface.size() != mesh_.boundary.size())
    fem::update_boundary_faces(mesh_);
  // After a remesh every node has its h (inserted nodes take their edge's): the element loop
  // below is then skipped (0.10 s of a 207k-node 3D remesh, bench/solver).
  if (std::all_of(nodes.h.begin(), nodes.h.end(), [](double h) { return h > 0.0; })) {
    scheme_.set_mesh(mesh_);
    return;
  }
  std::vector<double> size_sum(nodes.size(), 0.0);
  std::vector<int> count(nodes.size(), 0);
  for (const auto& element : mesh_.elements.nodes) {
    std::array<Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = nodes.x[static_cast<std::size_t>(element[a])];
    fem::SimplexGeometry<Dim> g;
    if (!fem::compute_geometry<Dim>(x, g)) continue;
    for (auto node : element) {
      size_sum[static_cast<std::size_t>(node)] += g.size;
      ++count[static_cast<std::size_t>(node)];
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (!(nodes.h[i] > 0.0) && count[i] > 0) nodes.h[i] = size_sum[i] / count[i];
  scheme_.set_mesh(mesh_);
}

template <int Dim>
double PfemSimulation<Dim>::limited_dt() const {
  // Displacement over dt estimated from the speed at the step start plus what gravity
  // adds in one step (the nodal acceleration is too spiky after remeshing to be used).
  const auto& nodes = mesh_.nodes;
  double gravity = 0.0;
  for (int d = 0; d < Dim; ++d) gravity += scheme_.settings().gravity[d] * scheme_.settings().gravity[d];
  gravity = std::sqrt(gravity);
  double dt = std::min(dt_, settings_.dt);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.kind[i] != NodeKind::fluid || !(nodes.h[i] > 0.0)) continue;
    double speed = 0.0;
    for (int d = 0; d < Dim; ++d) speed += nodes.v[i][d] * nodes.v[i][d];
    const double reach = std::sqrt(speed) + gravity * dt;
    if (reach > 0.0) dt = std::min(dt, settings_.cfl * nodes.h[i] / reach);
  }
  return std::max(dt, std::min(settings_.dt_min, settings_.dt));
}

template <int Dim>
void PfemSimulation<Dim>::save_step_start() {
  auto& nodes = mesh_.nodes;
  nodes.x_old = nodes.x;
  nodes.v_old = nodes.v;
  nodes.p_old = nodes.p;
  a_start_ = nodes.a;
  p_rate_start_ = nodes.p_rate;
}

template <int Dim>
void PfemSimulation<Dim>::restore_step_start() {
  auto& nodes = mesh_.nodes;
  nodes.x = nodes.x_old;
  nodes.v = nodes.v_old;
  nodes.p = nodes.p_old;
  // The scheme updates a and p_rate at the end of every attempt, converged or not: a retry
  // must start from the history of the step start, not from the failed attempt's.
  nodes.a = a_start_;
  nodes.p_rate = p_rate_start_;
}

namespace {

template <int Dim>
bool finite(const Vec<Dim>& x) {
  for (double c : x)
    if (!std::isfinite(c)) return false;
  return true;
}

template <int Dim>
bool node_finite(const Nodes<Dim>& nodes, std::size_t i) {
  return finite<Dim>(nodes.x[i]) && finite<Dim>(nodes.v[i]) && std::isfinite(nodes.p[i]) &&
         finite<Dim>(nodes.a[i]) && std::isfinite(nodes.p_rate[i]);
}

template <int Dim>
bool all_nodes_finite(const Nodes<Dim>& nodes) {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (!node_finite(nodes, i)) return false;
  return true;
}

}  // namespace

template <int Dim>
TimeState PfemSimulation<Dim>::time_state() const {
  return TimeState{time_, step_, dt_, escaped_nodes_, escaped_volume_};
}

template <int Dim>
void PfemSimulation<Dim>::resume(const TimeState& state) {
  time_ = state.time;
  step_ = state.step;
  dt_ = state.dt;
  escaped_nodes_ = state.escaped_nodes;
  for (std::size_t m = 0; m < escaped_volume_.size() && m < state.escaped_volume_per_material.size(); ++m)
    escaped_volume_[m] = state.escaped_volume_per_material[m];
}

template <int Dim>
void PfemSimulation<Dim>::set_escape_domain(EscapeDomain<Dim> domain) {
  escape_ = std::move(domain);
  escape_resolved_ = false;
}

// Before the remesh of a step: nodes that the last step carried out of the domain go
// (escaped_nodes.hpp). Without a remesher the scheme is given the renumbered mesh.
template <int Dim>
void PfemSimulation<Dim>::remove_escaped() {
  if (!escape_resolved_) {
    resolve_escape_domain(mesh_, escape_);
    escape_resolved_ = true;
  }
  const auto result = remove_escaped_nodes(mesh_, escape_, escaped_volume_.size());
  if (result.removed == 0) return;
  escaped_nodes_ += result.removed;
  for (std::size_t m = 0; m < escaped_volume_.size(); ++m) escaped_volume_[m] += result.volume_per_material[m];
  if (!remesher_) prepare_mesh();
}

// Where the failed attempt went wrong: the first node with a non-finite value, else the
// fastest fluid node (a blow-up shows as a runaway speed before it becomes a NaN).
template <int Dim>
DivergenceError PfemSimulation<Dim>::divergence_error(const StepStatistics& stats, double dt, int cutbacks,
                                                      bool values_finite) const {
  const auto& nodes = mesh_.nodes;
  std::size_t worst = nodes.size();
  double worst_speed = -1.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!node_finite(nodes, i)) {
      worst = i;
      break;
    }
    if (nodes.kind[i] != NodeKind::fluid) continue;
    double s = 0.0;
    for (int d = 0; d < Dim; ++d) s += nodes.v[i][d] * nodes.v[i][d];
    if (s > worst_speed) {
      worst_speed = s;
      worst = i;
    }
  }
  std::vector<double> where(Dim, 0.0);
  std::string material = "none";
  std::string node_text = "no fluid node";
  if (worst < nodes.size()) {
    // A position that blew up says nothing: then the node's position at the step start.
    const auto& x = finite<Dim>(nodes.x[worst]) ? nodes.x[worst] : nodes.x_old[worst];
    for (int d = 0; d < Dim; ++d) where[d] = x[d];
    const auto m = nodes.material[worst];
    if (nodes.kind[worst] != NodeKind::fluid) material = "rigid wall";
    else if (m >= 0 && static_cast<std::size_t>(m) < mesh_.material_names.size()) material = mesh_.material_names[m];
    else if (m >= 0 && static_cast<std::size_t>(m) < scheme_.materials().materials.size())
      material = scheme_.materials().materials[m].name;
    node_text = fmt::format("{} node {} ({}) at ({:.6g})", values_finite ? "fastest" : "first non-finite", worst,
                            material, fmt::join(where, ", "));
  }
  const std::string reason = !values_finite            ? "non-finite values (NaN or Inf)"
                             : stats.inverted_element ? "inverted elements"
                                                      : fmt::format("no convergence in {} iterations (e_v {:.3g}, e_p {:.3g})",
                                                                    stats.iterations, stats.velocity_error, stats.pressure_error);
  return DivergenceError(fmt::format("step diverged at t = {:.6g} s (step {}): {} with dt = {:.3g} s after {} cut-backs "
                                     "(limits: dt_min = {:.3g} s, {} cut-backs); {}",
                                     time_, step_ + 1, reason, dt, cutbacks, settings_.dt_min, settings_.max_cutbacks,
                                     node_text),
                         time_, where, material);
}

template <int Dim>
std::vector<double> PfemSimulation<Dim>::volume_per_material() const {
  std::vector<double> volume(std::max<std::size_t>(scheme_.materials().materials.size(), 1), 0.0);
  const auto& nodes = mesh_.nodes;
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e) {
    std::array<Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = nodes.x[static_cast<std::size_t>(mesh_.elements.nodes[e][a])];
    const auto material = static_cast<std::size_t>(std::max(mesh_.elements.material[e], 0));
    volume[std::min(material, volume.size() - 1)] += std::abs(fem::signed_volume<Dim>(x));
  }
  return volume;
}

template <int Dim>
void PfemSimulation<Dim>::fill_report(StepReport& report) const {
  const auto& nodes = mesh_.nodes;
  const auto& mass = scheme_.nodal_mass();
  const auto& gravity = scheme_.settings().gravity;
  report.node_count = nodes.size();
  report.element_count = mesh_.elements.size();
  report.volume_per_material = volume_per_material();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.kind[i] != NodeKind::fluid) continue;
    double speed2 = 0.0, height = 0.0;
    for (int d = 0; d < Dim; ++d) {
      speed2 += nodes.v[i][d] * nodes.v[i][d];
      height -= gravity[d] * nodes.x[i][d];
    }
    const double m = i < mass.size() ? mass[i] : 0.0;
    report.kinetic_energy += 0.5 * m * speed2;
    report.potential_energy += m * height;
    report.max_speed = std::max(report.max_speed, std::sqrt(speed2));
  }
}

template <int Dim>
StepReport PfemSimulation<Dim>::step() {
  StepReport report;
  remove_escaped();
  if (remesher_) {
    const auto start = std::chrono::steady_clock::now();
    // The remesh remaps the momentum (remesh_momentum.hpp): the lumped mass that changes
    // hands carries its velocity. Not on the first remesh of a run, which builds the initial
    // state from prep's mesh with the velocities as given.
    const bool remap = settings_.remap_momentum && step_ > 0;
    std::vector<char> remapped;  // empty: every material
    if (remap && settings_.remap_frictional_only)
      for (const auto& material : scheme_.materials().materials)
        remapped.push_back(material.model == MaterialModel::frictional_viscoplastic ? 1 : 0);
    const auto before = remap ? momentum_snapshot<Dim>(mesh_, scheme_.materials(), std::move(remapped)) : MomentumSnapshot<Dim>{};
    scheme_.release_mesh_storage();
    remesher_(mesh_);
    prepare_mesh();
    if (remap) report.remap = remap_momentum<Dim>(mesh_, scheme_.materials(), before);
    report.remesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  save_step_start();
  double dt = limited_dt();
  for (;;) {
    const auto stats = scheme_.solve_step(mesh_, dt);
    const bool values_finite = stats.finite && all_nodes_finite(mesh_.nodes);
    if (values_finite && stats.converged && !stats.inverted_element) {
      report.scheme = stats;
      report.wall_contacts = wall_contact_.keep_on_fluid_side(mesh_.nodes.x_old, mesh_.nodes);
      break;
    }
    if (dt * 0.5 < settings_.dt_min || report.cutbacks >= settings_.max_cutbacks) {
      auto error = divergence_error(stats, dt, report.cutbacks, values_finite);
      restore_step_start();
      throw error;
    }
    restore_step_start();
    dt *= 0.5;
    ++report.cutbacks;
  }
  time_ += dt;
  ++step_;
  dt_ = std::min(settings_.dt, dt * (report.cutbacks > 0 ? 1.0 : settings_.dt_growth));
  report.step = step_;
  report.time = time_;
  report.dt = dt;
  report.escaped_nodes = escaped_nodes_;
  report.escaped_volume_per_material = escaped_volume_;
  fill_report(report);
  return report;
}

template <int Dim>
void PfemSimulation<Dim>::run(const StepCallback& callback) {
  const double end = settings_.end_time;
  while (time_ < end * (1.0 - 1.0e-12)) {
    // Land exactly on end_time rather than overshooting by a fraction of a step.
    const double remaining = end - time_;
    const double saved = settings_.dt;
    if (remaining < settings_.dt) settings_.dt = remaining;
    StepReport report;
    try {
      report = step();
    } catch (...) {
      settings_.dt = saved;
      throw;
    }
    settings_.dt = saved;
    if (callback && !callback(report, mesh_)) break;
  }
}

template void ensure_node_fields<2>(Nodes<2>&);
template void ensure_node_fields<3>(Nodes<3>&);
template class PfemSimulation<2>;
template class PfemSimulation<3>;

}  // namespace slidewave::solver
