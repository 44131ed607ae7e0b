// slidewave run: build/mesh.msh -> run/ (snapshots + run.xdmf, monitors.h5, envelopes.h5,
// checkpoint.h5). docs/restart.md tells the user's side of checkpoints and restarts.
//
// The stage reads the initial point cloud written by `slidewave prep`, gives every part its
// material and initial velocity, and advances the PFEM (solver/time) to end_time, remeshing
// every step (solver/remesh). monitors.h5 gets one row for the initial state (t = 0) and one
// after every step (the scheme's own columns, then the probes and sections of
// solver/monitors); every snapshot_interval a snapshot goes to run/snapshots/ and run.xdmf is
// rewritten. The full state (mesh, time loop, monitor rows, envelope accumulators, output
// schedule) goes to run/checkpoint.h5 every checkpoint_interval, at the end, on SIGINT or
// SIGTERM (exit 128 + signal) and when the run diverges (exit 1, the last good step);
// `--restart` continues from it and writes the same bytes as an uninterrupted run.
// Every file is written in memory, then under a temporary name, then renamed: a full disk or
// a kill leaves the previous file or none, never half of one.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "formats/msh_file.hpp"
#include "formats/prep_manifest.hpp"
#include "postproc/georef_reader.hpp"
#include "postproc/run_setup.hpp"
#include "solver/checkpoint/checkpoint.hpp"
#include "solver/fem/element_geometry.hpp"
#include "solver/fem/mesh_topology.hpp"
#include "solver/materials/material_config.hpp"
#include "solver/mesh/measures.hpp"
#include "solver/mesh/mesh_from_msh.hpp"
#include "solver/monitors/envelope_file.hpp"
#include "solver/monitors/monitor_table.hpp"
#include "solver/monitors/run_monitors.hpp"
#include "solver/output/snapshot_series.hpp"
#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"
#include "solver/time/rigid_surface.hpp"

namespace slidewave::cli {
namespace {

namespace fs = std::filesystem;
using solver::monitors::Column;
using solver::monitors::MonitorTable;

formats::Diagnostic problem(const fs::path& file, const std::string& key, const std::string& message) {
  formats::Diagnostic d;
  d.file = file;
  d.key = key;
  d.message = message;
  return d;
}

// The scheme's columns of monitors.h5 (docs/results-layout.md), in order; the probes and
// sections of RunMonitors follow.
std::vector<Column> scheme_columns(const std::vector<std::string>& materials, int dim) {
  const std::string volume_unit = dim == 2 ? "m2" : "m3";
  const std::string energy_unit = dim == 2 ? "J m-1" : "J";
  std::vector<Column> c{{"time", "s", "simulated time at the end of the step (0: the initial state)"},
                        {"dt", "s", "time step (0 in the row of the initial state)"},
                        {"iterations", "1", "nonlinear iterations of the two-step scheme"},
                        {"velocity_error", "1", "last relative velocity increment e_v"},
                        {"pressure_error", "1", "last relative pressure change e_p"},
                        {"cutbacks", "1", "time-step cut-backs this step needed"}};
  for (const auto& name : materials)
    c.push_back({"volume." + name, volume_unit, "volume of the elements of material " + name});
  for (const auto& name : materials)
    c.push_back({"escaped_volume." + name, volume_unit,
                 "volume of material " + name + " of the elements dropped with the nodes that left the domain since t = 0"});
  for (const auto& name : materials)
    c.push_back({"rebuild_volume." + name, volume_unit,
                 "volume of material " + name + " the remesh of this step added by rebuilding the mesh (new elements minus the "
                 "previous step's over the same nodes), before its volume correction"});
  for (const auto& name : materials)
    c.push_back({"correction_volume." + name, volume_unit,
                 "volume of material " + name + " the remesher's volume correction gave back at the remesh of this step "
                 "(negative: took away)"});
  c.push_back({"escaped_nodes", "1", "nodes removed since t = 0 because they left the domain"});
  c.push_back({"kinetic_energy", energy_unit, "kinetic energy of the fluid nodes"});
  c.push_back({"potential_energy", energy_unit, "potential energy of the fluid nodes (origin of the frame)"});
  c.push_back({"max_speed", "m s-1", "largest speed of the fluid nodes"});
  const char* axes[3] = {"x", "y", "z"};
  for (int d = 0; d < dim; ++d) {
    c.push_back({std::string("extent.") + axes[d] + "_min", "m", std::string("smallest ") + axes[d] + " of the meshed fluid nodes"});
    c.push_back({std::string("extent.") + axes[d] + "_max", "m",
                 std::string("largest ") + axes[d] + " of the meshed fluid nodes (x: the surge front)"});
  }
  c.push_back({"nodes", "1", "nodes of the point cloud"});
  c.push_back({"elements", "1", "elements after remeshing"});
  return c;
}

// What the last remesh did to each material's volume (RemeshStats, by material index): the
// rebuild_volume.* and correction_volume.* columns of the row of its step.
struct RemeshVolumes {
  std::vector<double> rebuild, correction;
};

// The scheme's part of a row, in the order of scheme_columns.
template <int Dim>
std::vector<double> scheme_row(const solver::StepReport& r, const RemeshVolumes& remeshed, const solver::ParticleMesh<Dim>& mesh,
                               std::size_t materials) {
  std::vector<double> row{r.time, r.dt, static_cast<double>(r.scheme.iterations), r.scheme.velocity_error,
                          r.scheme.pressure_error, static_cast<double>(r.cutbacks)};
  const auto entry = [](const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : 0.0; };
  for (std::size_t k = 0; k < materials; ++k) row.push_back(entry(r.volume_per_material, k));
  for (std::size_t k = 0; k < materials; ++k) row.push_back(entry(r.escaped_volume_per_material, k));
  for (std::size_t k = 0; k < materials; ++k) row.push_back(entry(remeshed.rebuild, k));
  for (std::size_t k = 0; k < materials; ++k) row.push_back(entry(remeshed.correction, k));
  row.push_back(static_cast<double>(r.escaped_nodes));
  row.push_back(r.kinetic_energy);
  row.push_back(r.potential_energy);
  row.push_back(r.max_speed);
  // Bounding box of the fluid nodes that are in an element (spray excluded): the surge
  // front of a dam break is extent.x_max.
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::quiet_NaN());
  hi.fill(std::numeric_limits<double>::quiet_NaN());
  bool any = false;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    if (mesh.nodes.kind[i] != solver::NodeKind::fluid || mesh.nodes.isolated[i]) continue;
    for (int d = 0; d < Dim; ++d) {
      const double x = mesh.nodes.x[i][d];
      lo[d] = any ? std::min(lo[d], x) : x;
      hi[d] = any ? std::max(hi[d], x) : x;
    }
    any = true;
  }
  for (int d = 0; d < Dim; ++d) {
    row.push_back(lo[static_cast<std::size_t>(d)]);
    row.push_back(hi[static_cast<std::size_t>(d)]);
  }
  row.push_back(static_cast<double>(r.node_count));
  row.push_back(static_cast<double>(r.element_count));
  return row;
}

// The rigid faces of prep's mesh (the groups that are rigid walls by definition: DESIGN, Solver),
// each once even where groups share an entity, in the frame of the point cloud.
template <int Dim>
std::vector<typename solver::RigidSurface<Dim>::Face> rigid_faces(const formats::MshFile& msh) {
  const auto& faces = msh.elements_of_dim(Dim - 1);
  std::vector<char> rigid(faces.size(), 0);
  for (const char* group : {"terrain", "basal", "dam", "wall", "slip"})
    for (const auto f : msh.elements_in_group(Dim - 1, group)) rigid[f] = 1;
  std::vector<typename solver::RigidSurface<Dim>::Face> out;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!rigid[f]) continue;
    typename solver::RigidSurface<Dim>::Face face{};
    for (int k = 0; k < Dim; ++k)
      for (int d = 0; d < Dim; ++d) face[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] =
          msh.nodes[static_cast<std::size_t>(faces.node(f, k))][static_cast<std::size_t>(d)];
    out.push_back(face);
  }
  return out;
}

// The report of the initial state, for the t = 0 row: volumes of the remeshed initial
// cloud, energies with the lumped element mass rho V_e / (Dim + 1) per node (the scheme's
// nodal mass, which it only assembles inside a step). No step yet: dt, iterations and
// cut-backs are 0, the residuals NaN.
template <int Dim>
solver::StepReport initial_report(const solver::ParticleMesh<Dim>& mesh, const solver::MaterialTable& materials,
                                  const std::array<double, 3>& gravity) {
  solver::StepReport r;
  r.scheme.velocity_error = r.scheme.pressure_error = std::numeric_limits<double>::quiet_NaN();
  r.node_count = mesh.nodes.size();
  r.element_count = mesh.elements.size();
  const std::size_t count = std::max<std::size_t>(materials.materials.size(), 1);
  r.volume_per_material.assign(count, 0.0);
  r.escaped_volume_per_material.assign(count, 0.0);
  std::vector<double> mass(mesh.nodes.size(), 0.0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    std::array<solver::Vec<Dim>, Dim + 1> x;
    for (int a = 0; a < Dim + 1; ++a) x[a] = mesh.nodes.x[static_cast<std::size_t>(mesh.elements.nodes[e][a])];
    const double volume = std::abs(solver::fem::signed_volume<Dim>(x));
    const auto m = std::min(static_cast<std::size_t>(std::max(mesh.elements.material[e], 0)), count - 1);
    r.volume_per_material[m] += volume;
    const double density = m < materials.materials.size() ? materials.materials[m].density : 0.0;
    for (auto node : mesh.elements.nodes[e]) mass[static_cast<std::size_t>(node)] += density * volume / (Dim + 1);
  }
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    if (mesh.nodes.kind[i] != solver::NodeKind::fluid) continue;
    double speed2 = 0.0, height = 0.0;
    for (int d = 0; d < Dim; ++d) {
      speed2 += mesh.nodes.v[i][d] * mesh.nodes.v[i][d];
      height -= gravity[static_cast<std::size_t>(d)] * mesh.nodes.x[i][d];
    }
    r.kinetic_energy += 0.5 * mass[i] * speed2;
    r.potential_energy += mass[i] * height;
    r.max_speed = std::max(r.max_speed, std::sqrt(speed2));
  }
  return r;
}

// When the next output of a periodic kind (snapshot, checkpoint) is due, in simulated time.
struct Schedule {
  double interval = 0.0;  // s; <= 0: never
  double next = 0.0;      // s

  bool due(double time) const { return interval > 0.0 && time >= next - 1e-9 * interval; }
  // The first multiple of the interval after `time`.
  void passed(double time) {
    if (interval > 0.0) next = (std::floor(time / interval + 1e-9) + 1.0) * interval;
  }
};

std::vector<solver::checkpoint::MonitorColumnRows> rows_of(const MonitorTable& table) {
  std::vector<solver::checkpoint::MonitorColumnRows> rows;
  for (std::size_t c = 0; c < table.columns().size(); ++c) {
    const auto& column = table.columns()[c];
    rows.push_back({column.name, column.units, column.description, table.values(c)});
  }
  return rows;
}

// The checkpoint's rows into `table`, whose columns this run declared: the case must still
// declare the same ones (a probe added to case.toml after the run started cannot be
// continued: it has no history).
void restore_rows(const fs::path& checkpoint, const std::vector<solver::checkpoint::MonitorColumnRows>& rows,
                  MonitorTable& table) {
  std::vector<std::string> expected, found;
  for (const auto& c : table.columns()) expected.push_back(c.name);
  for (const auto& c : rows) found.push_back(c.name);
  if (expected != found)
    throw formats::InputError(problem(
        checkpoint, "",
        fmt::format("the checkpoint's monitor columns ({}) are not those of the case ({}): case.toml changed since the "
                    "run started (materials, probes, sections); run again without --restart",
                    fmt::join(found, ", "), fmt::join(expected, ", "))));
  MonitorTable restored(table.columns());
  const std::size_t count = rows.empty() ? 0 : rows.front().values.size();
  std::vector<double> row(rows.size());
  for (std::size_t r = 0; r < count; ++r) {
    for (std::size_t c = 0; c < rows.size(); ++c) row[c] = rows[c].values[r];
    restored.append_row(row);
  }
  table = std::move(restored);
}

// " (N MB free on its device)": a failed write is most often a full disk.
std::string free_space_note(const fs::path& folder) {
  std::error_code ec;
  const auto space = fs::space(folder, ec);
  if (ec) return {};
  return fmt::format(" ({:.3g} MB free on its device)", static_cast<double>(space.available) / 1.0e6);
}

// Runs `write`, turning an I/O failure into a message that names the output and says what
// became of it (atomic writes: the previous version, or nothing).
template <class Write>
void write_output(const fs::path& path, Write&& write) {
  try {
    std::forward<Write>(write)();
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot write {}{}: {}; the previous version of the file, if any, is left as it was",
                                         path.string(), free_space_note(path.parent_path()), e.what()));
  }
}

// run/ must be a folder this process can write in, before any long work: creating it and
// reserving a temporary name there (removed again) proves both.
void check_output_folder(const fs::path& run_dir) {
  try {
    fs::create_directories(run_dir / "snapshots");
    // A run killed while it wrote (SIGKILL, no chance to clean up) left its temporaries.
    const auto stale =
        formats::remove_stale_temporaries(run_dir) + formats::remove_stale_temporaries(run_dir / "snapshots");
    if (stale > 0) spdlog::info("run: removed {} temporary files a killed run left in {}", stale, run_dir.string());
    formats::AtomicFile probe(run_dir / "snapshots" / ".write-test", formats::Overwrite::allow);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot write the run's outputs in {}: {}", run_dir.string(), e.what()));
  }
}

// A [solver] linear solver (the case file has checked the name). Iterative solves of K stop
// at 0.1x the nonlinear velocity tolerance: the scheme stops iterating on |dv| / |v|, and an
// inexact increment dv leaves an error of its own in v. Measured on fritz-2d (RES=ci, K by
// cg_jacobi): at 10x the tolerance the fr28 wave amplitude at P4 was 0.164 m against
// cholmod's 0.089 and the runout 1.2% longer; at 0.1x every quantity is within 2% of cholmod's
// (P4 0.091 m, runout and duration equal), for 4 instead of 2 CG iterations per solve on
// the 3D column of bench/solver. H's solution is the pressure iterate itself, which the
// pressure tolerance judges: its solves go 100x below it.
solver::linalg::SolverSettings linear_solver(const std::string& name, double tolerance) {
  solver::linalg::SolverSettings s;
  s.kind = solver::linalg::solver_kind_from_name(name);
  s.tolerance = tolerance;
  return s;
}

// The case's parts with the index of their material (an unknown material is an input error,
// before any long work).
std::vector<solver::PartAssignment> part_assignments(const formats::CaseConfig& config,
                                                     const solver::MaterialTable& materials) {
  std::vector<solver::PartAssignment> parts;
  for (const auto& part : config.parts) {
    const int index = solver::material_index(materials, part.material);
    if (index < 0)
      throw formats::InputError(problem(config.case_file, "parts." + part.group + ".material",
                                        "unknown material '" + part.material + "'"));
    parts.push_back({part.group, index, part.initial_velocity});
  }
  return parts;
}

// prep's georeference (terrain cases), refused when prep made it for another AOI.
std::optional<postproc::Georef> prep_georef(const formats::CaseConfig& config) {
  const fs::path path = config.case_dir / "build" / "georef.json";
  if (!config.terrain || !fs::exists(path)) return std::nullopt;
  auto georef = postproc::read_georef(path);
  if (auto problems = postproc::check_prep_matches_case(config, georef, path); !problems.empty())
    throw formats::InputError(std::move(problems));
  return georef;
}

// The scheme's settings from [solver].
template <int Dim>
solver::SchemeSettings<Dim> scheme_settings(const formats::SolverSection& s) {
  solver::SchemeSettings<Dim> scheme;
  for (int d = 0; d < Dim; ++d) scheme.gravity[d] = s.gravity[static_cast<std::size_t>(d)];
  scheme.velocity_tolerance = s.velocity_tolerance;
  scheme.pressure_tolerance = s.pressure_tolerance;
  scheme.max_iterations = s.max_iterations;
  scheme.momentum_solver = linear_solver(s.momentum_solver, 0.1 * s.velocity_tolerance);
  scheme.pressure_solver = linear_solver(s.pressure_solver, 0.01 * s.pressure_tolerance);
  return scheme;
}

// The time loop's settings from [solver] and the command line.
solver::TimeSettings time_settings(const formats::SolverSection& s, const RunOptions& run_options) {
  solver::TimeSettings time;
  time.end_time = run_options.end_time.value_or(s.end_time);
  time.dt = s.dt;
  time.dt_min = s.dt_min;
  time.cfl = s.cfl;
  time.max_cutbacks = s.max_cutbacks;
  time.threads = run_options.threads.value_or(s.threads);
  time.remap_momentum = s.remesh_momentum != "off";
  time.remap_frictional_only = s.remesh_momentum == "slides";
  // cli/main.cpp sets PASSIVE unless the user chose: a library caller may have left it unset.
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  const char* spin_count = std::getenv("GOMP_SPINCOUNT");
  spdlog::info("run: {} threads (0: all cores), OMP_WAIT_POLICY={}{}{}", time.threads,
               wait_policy ? wait_policy : "unset (OpenMP threads spin while they wait)",
               spin_count ? ", GOMP_SPINCOUNT=" : "", spin_count ? spin_count : "");
  return time;
}

// solver.volume_reference = "initial": the volume correction's target is each material's
// volume at t = 0 (the first row of monitors.h5, so a restart finds the same) minus what has
// left the domain since (the simulation's count, current when it remeshes: escaped nodes go
// just before). Empty until the t = 0 row exists: the first remesh is not corrected anyway.
template <int Dim>
struct VolumeReference {
  std::vector<double> initial;
  const solver::PfemSimulation<Dim>* simulation = nullptr;
};

// The remesh the simulation calls before every step (and the run once on the initial cloud).
// Copies share the reference and the volumes of the last remesh (the simulation keeps a copy).
template <int Dim>
struct RemeshStep {
  solver::RemeshSettings settings;
  std::shared_ptr<const solver::RigidSurface<Dim>> ground;  // terrain cases: nodes under it are lifted
  std::shared_ptr<VolumeReference<Dim>> reference = std::make_shared<VolumeReference<Dim>>();
  std::shared_ptr<RemeshVolumes> remeshed = std::make_shared<RemeshVolumes>();

  void operator()(solver::ParticleMesh<Dim>& m) const {
    if (ground)
      if (const auto lifted = solver::lift_fluid_nodes(*ground, m.nodes, 0.05))
        spdlog::debug("run: {} fluid nodes under the terrain lifted back onto it", lifted);
    auto step_settings = settings;
    if (!reference->initial.empty()) {
      step_settings.reference_volume = reference->initial;
      if (reference->simulation) {
        const auto escaped = reference->simulation->time_state().escaped_volume_per_material;
        for (std::size_t k = 0; k < step_settings.reference_volume.size() && k < escaped.size(); ++k)
          step_settings.reference_volume[k] -= escaped[k];
      }
    }
    const auto stats = solver::remesh<Dim>(m, step_settings);
    remeshed->rebuild = stats.rebuild_volume_per_material;
    remeshed->correction = stats.correction_volume_per_material;
    // The remesh's own volume change (-vv): before (previous mesh), rebuilt, after the correction.
    spdlog::debug("remesh: fluid volume {:.6g} -> {:.6g} -> {:.6g}, {} surface / {} interface nodes moved "
                  "(max {:.2f} / {:.2f} h), {} dropped as dry, {} isolated",
                  stats.volume_before, stats.volume_rebuilt, stats.volume_after, stats.surface_nodes_moved,
                  stats.interface_nodes_moved, stats.max_surface_offset, stats.max_interface_offset, stats.dropped_dry,
                  stats.isolated_nodes);
  }
};

template <int Dim>
RemeshStep<Dim> remesh_step(const formats::CaseConfig& config, const formats::MshFile& msh,
                            const solver::ParticleMesh<Dim>& mesh, bool restart) {
  RemeshStep<Dim> step;
  step.settings.alpha = config.solver.alpha;
  step.settings.wall_contact_distance = config.solver.wall_contact_distance;
  step.settings.wall_touch_distance = config.solver.wall_touch_distance;
  // Lab cases: the first remesh of prep's part elements is corrected to their volume per
  // material (RemeshSettings::initial_volume). Prep meshed the experiment's fluid body,
  // while the first Delaunay domain of its nodes adds the wedges from the free surface to
  // the wall nodes above and ahead of it (cases/dambreak-3d/README.md). Not on terrain: a
  // lake is given by its level, and the wedges along its shore are no water over its
  // surface (measured on the Tujunga demo: the correction lowered the lake gauge at t = 0
  // to 758.84 m against the 760 m reservoir level). A restart's mesh is the remesher's own.
  if (!restart && !config.terrain) step.settings.initial_volume = solver::measure_per_material(mesh);
  // Terrain cases: fluid nodes more than a quarter of the mesh size under the rigid faces of
  // prep's mesh are lifted back onto them before each remesh (solver/time/rigid_surface.hpp).
  if (config.terrain) {
    step.ground = std::make_shared<const solver::RigidSurface<Dim>>(rigid_faces<Dim>(msh), 0.25 * config.mesh.size);
    spdlog::info("run: fluid nodes more than {:g} m under the {} rigid faces of the input mesh are lifted back onto them",
                 0.25 * config.mesh.size, step.ground->size());
  }
  return step;
}

// The run's files in run/ and what decides when they are written: monitors.h5 (a row per
// step) and envelopes.h5, the snapshots, the checkpoint. Every file is written whole under a
// temporary name (write_output says what became of it on failure).
template <int Dim>
class RunOutputs {
 public:
  RunOutputs(const fs::path& run_dir, const solver::monitors::MonitorSpec& spec, const std::vector<std::string>& materials,
             const formats::OutputSection& output)
      : run_dir_(run_dir),
        material_count_(materials.size()),
        monitors_(spec),
        table_(scheme_columns(materials, Dim)),
        snapshot_schedule_{output.snapshot_interval, 0.0},
        checkpoint_schedule_{output.checkpoint_interval, 0.0},
        snapshots_(run_dir) {
    table_.add_columns(monitors_.columns());
  }

  fs::path checkpoint_path() const { return run_dir_ / "checkpoint.h5"; }
  const MonitorTable& table() const { return table_; }
  std::size_t snapshot_count() const { return snapshots_.snapshots().size(); }

  // Continues a checkpoint's rows, envelopes and schedules; the case must still declare
  // the monitors it had (else an input error).
  void restore(const solver::checkpoint::Checkpoint<Dim>& restart) {
    restore_rows(checkpoint_path(), restart.monitors, table_);
    if (monitors_.envelope_state().has_value() != restart.envelopes.has_value())
      throw formats::InputError(problem(checkpoint_path(), "",
                                        "the checkpoint and the case disagree on map envelopes (case.toml changed since "
                                        "the run started?); run again without --restart"));
    if (restart.envelopes) {
      try {
        monitors_.restore_envelopes(*restart.envelopes);
      } catch (const std::invalid_argument& e) {
        throw formats::InputError(problem(checkpoint_path(), "", std::string("map envelopes: ") + e.what()));
      }
    }
    snapshot_schedule_.next = restart.next_snapshot_time;
    checkpoint_schedule_.next = restart.next_checkpoint_time;
    // Snapshots the interrupted run wrote after its checkpoint go: they are written again.
    snapshots_.resume(restart.time.step);
  }

  // A fresh run replaces the previous run's (--overwrite): its snapshots would otherwise
  // stay listed in run/snapshots/, and its checkpoint would be taken by a later --restart
  // if this run were killed before its first one. `initial` (remeshed) is the row t = 0 of
  // monitors.h5, and it defines the initial lake of the map envelopes.
  void start(const solver::ParticleMesh<Dim>& initial, const solver::StepReport& report, const RemeshVolumes& remeshed) {
    snapshots_.resume(-1);
    std::error_code ignored;
    fs::remove(checkpoint_path(), ignored);
    append_row(report, remeshed, initial);
    snapshot_schedule_.passed(0.0);
    checkpoint_schedule_.passed(0.0);
  }

  void append_row(const solver::StepReport& report, const RemeshVolumes& remeshed, const solver::ParticleMesh<Dim>& mesh) {
    auto row = scheme_row<Dim>(report, remeshed, mesh, material_count_);
    const auto values = monitors_.sample(mesh, report.time);
    row.insert(row.end(), values.begin(), values.end());
    table_.append_row(row);
  }

  void write_monitors() {
    const fs::path monitors_path = run_dir_ / "monitors.h5", envelopes_path = run_dir_ / "envelopes.h5";
    write_output(monitors_path, [&] { table_.write(monitors_path); });
    if (const auto* maps = monitors_.envelopes())
      write_output(envelopes_path, [&] { solver::monitors::write_envelopes(envelopes_path, *maps); });
  }

  void write_snapshot(const solver::ParticleMesh<Dim>& m, double t, long step) {
    write_output(run_dir_ / solver::output::snapshot_name(step), [&] { snapshots_.write(m, t, step); });
  }

  // The whole state between two steps; the outputs it points to are written first, so that
  // a checkpoint never refers to rows or snapshots that are not on disk.
  void write_checkpoint(const solver::PfemSimulation<Dim>& simulation) {
    write_monitors();
    solver::checkpoint::Checkpoint<Dim> state;
    state.mesh = simulation.mesh();
    state.time = simulation.time_state();
    state.next_snapshot_time = snapshot_schedule_.next;
    state.snapshots_written = static_cast<long>(snapshots_.snapshots().size());
    state.next_checkpoint_time = checkpoint_schedule_.next;
    state.monitors = rows_of(table_);
    state.envelopes = monitors_.envelope_state();
    const fs::path path = checkpoint_path();
    write_output(path, [&] { solver::checkpoint::write_checkpoint<Dim>(path, state); });
  }

  // After a step: its row, and the snapshot and checkpoint when they are due.
  void after_step(const solver::StepReport& r, const RemeshVolumes& remeshed, const solver::ParticleMesh<Dim>& m,
                  const solver::PfemSimulation<Dim>& simulation) {
    append_row(r, remeshed, m);
    if (snapshot_schedule_.due(r.time)) {
      write_snapshot(m, r.time, r.step);
      snapshot_schedule_.passed(r.time);
      write_monitors();
    }
    if (checkpoint_schedule_.due(r.time)) {
      checkpoint_schedule_.passed(r.time);
      write_checkpoint(simulation);
    }
  }

 private:
  fs::path run_dir_;
  std::size_t material_count_;
  solver::monitors::RunMonitors<Dim> monitors_;
  MonitorTable table_;
  Schedule snapshot_schedule_, checkpoint_schedule_;
  solver::output::SnapshotSeries snapshots_;
};

// The warning at the end of a run that lost nodes across the domain's edge, against each
// material's initial volume (row 0 of monitors.h5 is the state at t = 0).
void warn_escaped(const solver::TimeState& state, const MonitorTable& table, const std::vector<std::string>& materials,
                  int dim) {
  if (state.escaped_nodes == 0) return;
  std::vector<std::string> escaped;
  for (std::size_t m = 0; m < materials.size() && m < state.escaped_volume_per_material.size(); ++m) {
    if (!(state.escaped_volume_per_material[m] > 0.0)) continue;
    const double initial = table.values("volume." + materials[m]).front();
    escaped.push_back(fmt::format("{:.4g} {} of {} ({:.3g}% of its initial volume)", state.escaped_volume_per_material[m],
                                  dim == 2 ? "m2" : "m3", materials[m],
                                  100.0 * state.escaped_volume_per_material[m] / std::max(initial, 1e-300)));
  }
  spdlog::warn("run: {} nodes left the domain and were removed, carrying {} (monitors.h5: escaped_volume.*)",
               state.escaped_nodes, fmt::join(escaped, ", "));
}

template <int Dim>
int run_dimension(const formats::CaseConfig& config, const RunOptions& run_options, const GlobalOptions& options) {
  // From here on Ctrl-C and SIGTERM stop the run between two steps, with a checkpoint.
  InterruptGuard interrupt;
  const fs::path msh_path = config.case_dir / "build" / "mesh.msh";
  const fs::path run_dir = config.case_dir / "run";
  if (!fs::exists(msh_path))
    throw formats::InputError(problem(msh_path, "", "no initial mesh: run `slidewave prep " + config.case_file.filename().string() + "` first"));
  // A build/ that prep made from other prep keys or inputs than the case's (exit 3).
  if (auto problems = formats::check_prep_manifest(config); !problems.empty()) throw formats::InputError(std::move(problems));

  // Materials, parts and monitors (bad input is an error here, before any long work).
  solver::MaterialTable materials = solver::material_table_from_case(config);
  std::vector<std::string> material_names;
  for (const auto& m : materials.materials) material_names.push_back(m.name);
  const auto parts = part_assignments(config, materials);
  const auto monitor_spec = postproc::make_monitor_spec(config, material_names, prep_georef(config), Dim);

  const fs::path checkpoint_path = run_dir / "checkpoint.h5";
  // A restart rewrites the files of its own run; a fresh run replaces nothing unasked.
  if (!run_options.restart)
    formats::check_writable({run_dir / "monitors.h5", run_dir / "run.xdmf", checkpoint_path, run_dir / "envelopes.h5"},
                            overwrite_policy(options));

  // Initial state: the msh point cloud, or the checkpoint (refused with exit 3 when damaged).
  std::optional<solver::checkpoint::Checkpoint<Dim>> restart;
  solver::ParticleMesh<Dim> mesh;
  const auto msh = formats::read_msh(msh_path);
  if (run_options.restart) {
    restart = solver::checkpoint::read_checkpoint<Dim>(checkpoint_path);
    mesh = std::move(restart->mesh);
    // The walls do not move: the checkpoint keeps nodes only, the faces come from the msh.
    mesh.walls = solver::particle_mesh_from_msh<Dim>(msh, parts, material_names).walls;
  } else {
    mesh = solver::particle_mesh_from_msh<Dim>(msh, parts, material_names);
  }
  const double start_time = restart ? restart->time.time : 0.0;
  spdlog::info("run: {} nodes, {} materials, {}D, from t = {} s{}", mesh.nodes.size(), materials.materials.size(), Dim,
               start_time, restart ? fmt::format(" (step {}, {})", restart->time.step, checkpoint_path.string()) : "");
  // Lab cases have no DEM: their probes and sections are checked against the mesh.
  if (!config.terrain)
    if (auto problems = postproc::check_monitors_in_mesh<Dim>(config, monitor_spec, mesh); !problems.empty())
      throw formats::InputError(std::move(problems));
  check_output_folder(run_dir);

  const auto& s = config.solver;
  const auto scheme = scheme_settings<Dim>(s);
  const auto time = time_settings(s, run_options);
  const auto remesh = remesh_step<Dim>(config, msh, mesh, restart.has_value());

  // The monitors: columns, and the rows and envelopes so far (a restart's, or t = 0's).
  RunOutputs<Dim> outputs(run_dir, monitor_spec, material_names, config.output);
  if (restart) {
    outputs.restore(*restart);
  } else {
    // The initial state, remeshed (the msh point cloud has no elements yet) on a copy: the
    // simulation remeshes at the start of its first step.
    solver::ParticleMesh<Dim> initial = mesh;
    remesh(initial);
    outputs.start(initial, initial_report<Dim>(initial, materials, s.gravity), *remesh.remeshed);
  }

  if (s.volume_reference == "initial")
    for (const auto& name : material_names)
      remesh.reference->initial.push_back(outputs.table().values("volume." + name).front());
  solver::PfemSimulation<Dim> simulation(std::move(mesh), materials, scheme, time, remesh);
  remesh.reference->simulation = &simulation;
  // Nodes that leave the domain (the rigid nodes' box plus a margin) are removed and their
  // volume counted (escaped_volume.* columns), rather than flying on until they break a step.
  solver::EscapeDomain<Dim> escape;
  escape.enabled = true;
  escape.plan_margin = !config.terrain;  // terrain: the AOI's edge is the end of the world
  escape.node_share = s.volume_reference == "initial";  // the remesher refills the rest (escaped_nodes.hpp)
  simulation.set_escape_domain(escape);
  if (restart) simulation.resume(restart->time);

  if (!restart) {
    // The first frame is prep's mesh, its elements and the free surface they bound. The flags
    // are set on a copy: the simulation's mesh keeps no faces, so that its first remesh
    // knows it did not build that mesh (remesh.hpp).
    auto first_frame = simulation.mesh();
    solver::fem::update_boundary_faces(first_frame);
    outputs.write_snapshot(first_frame, 0.0, 0);
    outputs.write_monitors();
  }

  auto progress = ProgressReporter::on_stderr(options.progress, "run");
  const double span = std::max(time.end_time - start_time, 1e-300);
  auto on_step = [&](const solver::StepReport& r, const solver::ParticleMesh<Dim>& m) {
    spdlog::debug("run: step {} t = {} s dt = {:.3g} s, {} iterations, {} cut-backs; CG iterations K {} H {}; "
                  "seconds: assembly {:.2f} K {:.2f} H {:.2f}", r.step, r.time, r.dt, r.scheme.iterations, r.cutbacks,
                  r.scheme.momentum_solver_iterations, r.scheme.pressure_solver_iterations, r.scheme.assembly_seconds,
                  r.scheme.momentum_solve_seconds, r.scheme.pressure_solve_seconds);
    outputs.after_step(r, *remesh.remeshed, m, simulation);
    progress.update((r.time - start_time) / span,
                    fmt::format("t={:.4g} s step {} dt={:.2e} s iter {}", r.time, r.step, r.dt, r.scheme.iterations));
    return !interrupt.requested();
  };

  try {
    simulation.run(on_step);
  } catch (const solver::DivergenceError& error) {
    progress.finish("diverged");
    // The simulation is back at the start of the failed step: the last good state.
    outputs.write_checkpoint(simulation);
    spdlog::error("run: {}; the checkpoint of the last good step (t = {} s, step {}) is in {}", error.what(),
                  simulation.time(), simulation.step_count(), checkpoint_path.string());
    return exit_code::failure;
  }
  outputs.write_checkpoint(simulation);
  if (interrupt.requested()) {
    progress.finish("interrupted");
    spdlog::error("run: {}: stopped at t = {} s, step {}, checkpoint in {}; continue with `slidewave run --restart {}`",
                  InterruptGuard::name(interrupt.signal()), simulation.time(), simulation.step_count(),
                  checkpoint_path.string(), config.case_file.filename().string());
    return interrupted_exit_code(interrupt.signal());
  }
  progress.finish(fmt::format("t={:.4g} s, {} steps", simulation.time(), simulation.step_count()));
  warn_escaped(simulation.time_state(), outputs.table(), material_names, Dim);
  spdlog::info("run: done at t = {} s after {} steps; {} snapshots in {}", simulation.time(), simulation.step_count(),
               outputs.snapshot_count(), run_dir.string());
  return exit_code::ok;
}

}  // namespace

int cmd_run(const formats::CaseConfig& config, const RunOptions& run_options, const GlobalOptions& options) {
  const int dimension = config.geometry ? config.geometry->dimension : 3;
  if (dimension == 2) return run_dimension<2>(config, run_options, options);
  return run_dimension<3>(config, run_options, options);
}

}  // namespace slidewave::cli
