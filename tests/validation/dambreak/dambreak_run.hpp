// The Martin & Moyce (1952) dam break, n^2 = 2: a water column a wide and 2a high released
// at t = 0 in a tank (no-slip walls by default, DamBreakSpec::wall_kind); the surge front
// z(t) along the bottom is compared with the digitized experiment in T = t sqrt(2 g / a),
// Z = z / a.
//
// No-slip or free-slip: the tank of the experiment has no-slip walls, and with water's
// viscosity the boundary layer (sqrt(nu t) ~ 0.3 mm at t = 0.1 s) is far thinner than an
// element, so the wall condition hardly shows at lab resolutions: measured at 10 and 20
// cells across the column, the front with free-slip walls is within 2% of a of the
// no-slip one (Z +21% vs +21% at T = 1.21, +6% vs +8% at T = 2.28 with 10 cells).
#pragma once

#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"
#include "../../unit/solver/column_meshes.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace slidewave::solver::testing {

struct FrontSample {
  double T = 0.0, Z = 0.0;       // dimensionless time and front position
  double volume_change = 0.0;    // (V - V0) / V0
  double time = 0.0;
  int iterations = 0;            // nonlinear iterations of the step
  bool to_tolerance = false;     // converged to e_v, e_p (not accepted under acceptance_factor)
};

struct DamBreakSpec {
  double a = 0.05715;            // column width (m): Martin & Moyce's 2.25 in
  double cells_per_width = 10;   // resolution: h = a / cells
  double tank_length_over_a = 5.0;
  double end_T = 3.2;
  double dt = 1.0e-3;
  int threads = 0;
  NodeKind wall_kind = NodeKind::rigid_noslip;  // the tank walls (`wall` of DESIGN)
  bool manage_nodes = true;   // RemeshSettings::manage_nodes
};

// The front: the largest x of the fluid nodes that are in an element (spray excluded).
inline double front_position(const ParticleMesh<2>& mesh) {
  double front = 0.0;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.kind[i] == NodeKind::fluid && !mesh.nodes.isolated[i]) front = std::max(front, mesh.nodes.x[i][0]);
  return front;
}

inline std::vector<FrontSample> run_dambreak_2d(const DamBreakSpec& spec, double* seconds_per_step = nullptr) {
  ColumnSpec column;
  column.width = spec.a;
  column.height = 2.0 * spec.a;
  column.spacing = spec.a / spec.cells_per_width;
  column.right_wall = false;
  column.tank_length = spec.tank_length_over_a * spec.a;
  column.wall_height = 3.0 * spec.a;
  column.wall_kind = spec.wall_kind;
  auto mesh = make_column_2d(column);

  SchemeSettings<2> scheme;
  scheme.gravity = {0.0, -9.81};
  TimeSettings time;
  const double time_scale = std::sqrt(2.0 * 9.81 / spec.a);
  time.end_time = spec.end_T / time_scale;
  time.dt = spec.dt;
  time.threads = spec.threads;
  RemeshSettings remesh_settings;
  remesh_settings.manage_nodes = spec.manage_nodes;
  PfemSimulation<2> simulation(std::move(mesh), water_table(), scheme, time,
                               [remesh_settings](ParticleMesh<2>& m) { remesh<2>(m, remesh_settings); });
  std::vector<FrontSample> samples;
  double volume0 = 0.0;
  simulation.run([&](const StepReport& report, const ParticleMesh<2>& m) {
    if (volume0 == 0.0) volume0 = spec.a * 2.0 * spec.a;
    FrontSample sample;
    sample.time = report.time;
    sample.T = report.time * time_scale;
    sample.Z = front_position(m) / spec.a;
    sample.volume_change = (report.volume_per_material[0] - volume0) / volume0;
    sample.iterations = report.scheme.iterations;
    sample.to_tolerance = report.scheme.converged && !report.scheme.loosely_converged;
    samples.push_back(sample);
    if (std::getenv("SLIDEWAVE_VERBOSE"))
      std::fprintf(stderr, "step %ld t %.4f T %.3f dt %.2g it %d cut %d e_v %.2g e_p %.2g Z %.3f dV %.2e nodes %zu elems %zu cg %d\n",
                   report.step, report.time, sample.T, report.dt, report.scheme.iterations, report.cutbacks,
                   report.scheme.velocity_error, report.scheme.pressure_error, sample.Z, sample.volume_change,
                   report.node_count, report.element_count, report.scheme.momentum_solver_iterations);
    return true;
  });
  (void)seconds_per_step;
  return samples;
}

// Martin & Moyce, pysph digitization: rows "case,T,Z" (case a1 or a2), '#' comments.
inline std::vector<std::pair<double, double>> read_martin_moyce(const std::string& path, const std::string& series) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("case", 0) == 0) continue;
    std::stringstream fields(line);
    std::string name, T, Z;
    std::getline(fields, name, ',');
    std::getline(fields, T, ',');
    std::getline(fields, Z, ',');
    if (name == series) rows.emplace_back(std::stod(T), std::stod(Z));
  }
  return rows;
}

// Z of the simulation at T (linear interpolation in the samples).
inline double front_at(const std::vector<FrontSample>& samples, double T) {
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].T >= T) {
      const auto& a = samples[k - 1];
      const auto& b = samples[k];
      const double s = (T - a.T) / (b.T - a.T);
      return a.Z + s * (b.Z - a.Z);
    }
  return samples.empty() ? 0.0 : samples.back().Z;
}

}  // namespace slidewave::solver::testing
