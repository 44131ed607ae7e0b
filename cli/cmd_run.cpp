// slidewave run: build/mesh.msh -> run/ (snapshots + run.xdmf, monitors.h5, checkpoint.h5).
//
// The stage reads the initial point cloud written by `slidewave prep`, gives every part its
// material and initial velocity, and advances the PFEM (solver/time) to end_time, remeshing
// every step (solver/remesh). After every step one row goes to run/monitors.h5 (the
// scheme's own columns, then the probes and sections of solver/monitors); every
// snapshot_interval a snapshot goes to run/snapshots/ and run.xdmf is rewritten. At the
// end, and when the run diverges, the full state goes to run/checkpoint.h5, from which
// --restart continues. Every file is written under a temporary name and renamed.
#include <spdlog/spdlog.h>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <filesystem>
#include <optional>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "formats/msh_file.hpp"
#include "postproc/georef_reader.hpp"
#include "postproc/run_setup.hpp"
#include "solver/materials/material_config.hpp"
#include "solver/mesh/mesh_from_msh.hpp"
#include "solver/monitors/envelope_file.hpp"
#include "solver/monitors/run_monitors.hpp"
#include "solver/output/monitor_file.hpp"
#include "solver/output/snapshot.hpp"
#include "solver/output/snapshot_series.hpp"
#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"

namespace slidewave::cli {
namespace {

namespace fs = std::filesystem;

formats::Diagnostic problem(const fs::path& file, const std::string& key, const std::string& message) {
  formats::Diagnostic d;
  d.file = file;
  d.key = key;
  d.message = message;
  return d;
}

// The scheme's columns of monitors.h5 (docs/results-layout.md).
struct SchemeColumns {
  std::size_t time, dt, iterations, velocity_error, pressure_error, cutbacks, kinetic, potential, max_speed, nodes, elements;
  std::vector<std::size_t> volume;
  std::vector<std::size_t> extent_min, extent_max;  // per axis
};

// Bounding box of the fluid nodes that are in an element (spray excluded): the surge
// front of a dam break is extent.x_max.
template <int Dim>
void fluid_extent(const solver::ParticleMesh<Dim>& mesh, std::array<double, 3>& lo, std::array<double, 3>& hi) {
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
}

SchemeColumns declare_columns(solver::output::MonitorFile& file, const std::vector<std::string>& materials, int dim) {
  SchemeColumns c;
  const std::string volume_unit = dim == 2 ? "m2" : "m3";
  const std::string energy_unit = dim == 2 ? "J m-1" : "J";
  c.time = file.add_column({"time", "s", "simulated time at the end of the step"});
  c.dt = file.add_column({"dt", "s", "time step"});
  c.iterations = file.add_column({"iterations", "1", "nonlinear iterations of the two-step scheme"});
  c.velocity_error = file.add_column({"velocity_error", "1", "last relative velocity increment e_v"});
  c.pressure_error = file.add_column({"pressure_error", "1", "last relative pressure change e_p"});
  c.cutbacks = file.add_column({"cutbacks", "1", "time-step cut-backs this step needed"});
  for (const auto& name : materials)
    c.volume.push_back(file.add_column({"volume." + name, volume_unit, "volume of the elements of material " + name}));
  c.kinetic = file.add_column({"kinetic_energy", energy_unit, "kinetic energy of the fluid nodes"});
  c.potential = file.add_column({"potential_energy", energy_unit, "potential energy of the fluid nodes (origin of the frame)"});
  c.max_speed = file.add_column({"max_speed", "m s-1", "largest speed of the fluid nodes"});
  const char* axes[3] = {"x", "y", "z"};
  for (int d = 0; d < dim; ++d) {
    c.extent_min.push_back(file.add_column({std::string("extent.") + axes[d] + "_min", "m",
                                            std::string("smallest ") + axes[d] + " of the meshed fluid nodes"}));
    c.extent_max.push_back(file.add_column({std::string("extent.") + axes[d] + "_max", "m",
                                            std::string("largest ") + axes[d] + " of the meshed fluid nodes (x: the surge front)"}));
  }
  c.nodes = file.add_column({"nodes", "1", "nodes of the point cloud"});
  c.elements = file.add_column({"elements", "1", "elements after remeshing"});
  return c;
}

solver::linalg::SolverSettings direct_solver() {
  solver::linalg::SolverSettings s;
  s.kind = solver::linalg::SolverKind::cholmod;
  return s;
}

template <int Dim>
int run_dimension(const formats::CaseConfig& config, const RunOptions& run_options, const GlobalOptions& options) {
  const fs::path msh_path = config.case_dir / "build" / "mesh.msh";
  const fs::path run_dir = config.case_dir / "run";
  if (!fs::exists(msh_path))
    throw formats::InputError(problem(msh_path, "", "no initial mesh: run `slidewave prep " + config.case_file.filename().string() + "` first"));

  // Materials and parts (bad references are input errors, before any long work).
  const solver::MaterialTable materials = solver::material_table_from_case(config);
  std::vector<std::string> material_names;
  for (const auto& m : materials.materials) material_names.push_back(m.name);
  std::vector<solver::PartAssignment> parts;
  for (const auto& part : config.parts) {
    const int index = solver::material_index(materials, part.material);
    if (index < 0)
      throw formats::InputError(problem(config.case_file, "parts." + part.group + ".material",
                                        "unknown material '" + part.material + "'"));
    parts.push_back({part.group, index, part.initial_velocity});
  }

  std::optional<postproc::Georef> georef;
  if (config.terrain && fs::exists(config.case_dir / "build" / "georef.json"))
    georef = postproc::read_georef(config.case_dir / "build" / "georef.json");
  const auto monitor_spec = postproc::make_monitor_spec(config, material_names, georef, Dim);

  const fs::path checkpoint = run_dir / "checkpoint.h5";
  const fs::path monitors_path = run_dir / "monitors.h5";
  if (!run_options.restart)
    formats::check_writable({monitors_path, run_dir / "run.xdmf", checkpoint}, overwrite_policy(options));

  // Initial state: the msh point cloud, or the checkpoint.
  solver::ParticleMesh<Dim> mesh;
  double start_time = 0.0;
  long start_step = 0;
  if (run_options.restart) {
    if (!fs::exists(checkpoint))
      throw formats::InputError(problem(checkpoint, "", "--restart needs run/checkpoint.h5, which does not exist"));
    mesh = solver::output::read_snapshot<Dim>(checkpoint, start_time, start_step);
  } else {
    const auto msh = formats::read_msh(msh_path);
    mesh = solver::particle_mesh_from_msh<Dim>(msh, parts, material_names);
  }
  spdlog::info("run: {} nodes, {} materials, {}D, from t = {} s", mesh.nodes.size(), materials.materials.size(), Dim,
               start_time);
  // Lab cases have no DEM: their probes and sections are checked against the mesh.
  if (!config.terrain)
    if (auto problems = postproc::check_monitors_in_mesh<Dim>(config, monitor_spec, mesh); !problems.empty())
      throw formats::InputError(std::move(problems));

  // Settings from [solver].
  const auto& s = config.solver;
  solver::SchemeSettings<Dim> scheme;
  for (int d = 0; d < Dim; ++d) scheme.gravity[d] = s.gravity[static_cast<std::size_t>(d)];
  scheme.velocity_tolerance = s.velocity_tolerance;
  scheme.pressure_tolerance = s.pressure_tolerance;
  scheme.max_iterations = s.max_iterations;
  scheme.momentum_solver = direct_solver();
  scheme.pressure_solver = direct_solver();
  solver::TimeSettings time;
  time.end_time = run_options.end_time.value_or(s.end_time);
  time.dt = s.dt;
  time.dt_min = s.dt_min;
  time.cfl = s.cfl;
  time.threads = run_options.threads.value_or(s.threads);
  solver::RemeshSettings remesh_settings;
  remesh_settings.alpha = s.alpha;

  solver::PfemSimulation<Dim> simulation(std::move(mesh), materials, scheme, time,
                                         [remesh_settings](solver::ParticleMesh<Dim>& m) {
                                           solver::remesh<Dim>(m, remesh_settings);
                                         });
  simulation.set_clock(start_time, start_step);

  // Outputs.
  fs::create_directories(run_dir / "snapshots");
  solver::output::SnapshotSeries snapshots(run_dir);
  solver::output::MonitorFile monitor_file(monitors_path);
  if (run_options.restart && fs::exists(monitors_path)) {
    monitor_file = solver::output::MonitorFile::read(monitors_path);
    monitor_file.truncate(static_cast<std::size_t>(start_step));
    snapshots.resume(start_step);
  }
  const auto columns = declare_columns(monitor_file, material_names, Dim);
  solver::monitors::RunMonitors<Dim> monitors(monitor_spec);
  std::vector<std::size_t> monitor_columns;
  for (const auto& column : monitors.columns())
    monitor_columns.push_back(monitor_file.add_column({column.name, column.units, column.description}));
  // The map envelopes (3D) start from the initial state: it defines the initial lake, from
  // which post tells the runup. The msh point cloud has no elements yet: sample a remeshed
  // copy (its row is not written; the monitor rows are one per step).
  if (!run_options.restart && monitors.envelopes()) {
    solver::ParticleMesh<Dim> initial = simulation.mesh();
    solver::remesh<Dim>(initial, remesh_settings);
    (void)monitors.sample(initial, start_time);
  }
  const fs::path envelopes_path = run_dir / "envelopes.h5";
  auto write_envelopes = [&] {
    if (const auto* maps = monitors.envelopes()) solver::monitors::write_envelopes(envelopes_path, *maps);
  };

  const double interval = config.output.snapshot_interval;
  long next_snapshot = interval > 0.0 ? static_cast<long>(std::floor(start_time / interval + 1e-9)) + 1 : 0;
  if (!run_options.restart) snapshots.write(simulation.mesh(), start_time, start_step);

  auto progress = ProgressReporter::on_stderr(options.progress, "run");
  const double span = std::max(time.end_time - start_time, 1e-300);
  auto on_step = [&](const solver::StepReport& r, const solver::ParticleMesh<Dim>& m) {
    monitor_file.set(columns.time, r.time);
    monitor_file.set(columns.dt, r.dt);
    monitor_file.set(columns.iterations, r.scheme.iterations);
    monitor_file.set(columns.velocity_error, r.scheme.velocity_error);
    monitor_file.set(columns.pressure_error, r.scheme.pressure_error);
    monitor_file.set(columns.cutbacks, r.cutbacks);
    for (std::size_t k = 0; k < columns.volume.size() && k < r.volume_per_material.size(); ++k)
      monitor_file.set(columns.volume[k], r.volume_per_material[k]);
    monitor_file.set(columns.kinetic, r.kinetic_energy);
    monitor_file.set(columns.potential, r.potential_energy);
    monitor_file.set(columns.max_speed, r.max_speed);
    std::array<double, 3> lo, hi;
    fluid_extent(m, lo, hi);
    for (int d = 0; d < Dim; ++d) {
      monitor_file.set(columns.extent_min[static_cast<std::size_t>(d)], lo[static_cast<std::size_t>(d)]);
      monitor_file.set(columns.extent_max[static_cast<std::size_t>(d)], hi[static_cast<std::size_t>(d)]);
    }
    monitor_file.set(columns.nodes, static_cast<double>(r.node_count));
    monitor_file.set(columns.elements, static_cast<double>(r.element_count));
    const auto values = monitors.sample(m, r.time);
    for (std::size_t k = 0; k < values.size() && k < monitor_columns.size(); ++k)
      monitor_file.set(monitor_columns[k], values[k]);
    monitor_file.end_row();
    if (interval > 0.0 && r.time >= next_snapshot * interval - 1e-9 * interval) {
      snapshots.write(m, r.time, r.step);
      monitor_file.flush();
      write_envelopes();
      next_snapshot = static_cast<long>(std::floor(r.time / interval + 1e-9)) + 1;
    }
    progress.update((r.time - start_time) / span,
                    fmt::format("t={:.4g} s step {} dt={:.2e} s iter {}", r.time, r.step, r.dt, r.scheme.iterations));
    return true;
  };

  try {
    simulation.run(on_step);
  } catch (const solver::DivergenceError& error) {
    progress.finish("diverged");
    monitor_file.flush();
    write_envelopes();
    solver::output::write_snapshot(checkpoint, simulation.mesh(), simulation.time(), simulation.step_count(),
                                   solver::output::SnapshotContent::full);
    spdlog::error("run: {} (checkpoint of the last good step in {})", error.what(), checkpoint.string());
    return 1;
  }
  progress.finish(fmt::format("t={:.4g} s, {} steps", simulation.time(), simulation.step_count()));
  monitor_file.flush();
  write_envelopes();
  solver::output::write_snapshot(checkpoint, simulation.mesh(), simulation.time(), simulation.step_count(),
                                 solver::output::SnapshotContent::full);
  spdlog::info("run: done at t = {} s after {} steps; {} snapshots in {}", simulation.time(), simulation.step_count(),
               snapshots.snapshots().size(), run_dir.string());
  return 0;
}

}  // namespace

int cmd_run(const formats::CaseConfig& config, const RunOptions& run_options, const GlobalOptions& options) {
  const int dimension = config.geometry ? config.geometry->dimension : 3;
  if (dimension == 2) return run_dimension<2>(config, run_options, options);
  return run_dimension<3>(config, run_options, options);
}

}  // namespace slidewave::cli
