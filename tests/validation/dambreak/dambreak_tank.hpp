// Dam breaks of the issue-3 cases in 2D and 3D from one dimension-generic setup, for the CI
// versions of cases/dambreak-3d and cases/dambreak-koshizuka-2d (the 2D Martin & Moyce test
// has its own helpers in dambreak_run.hpp).
//
// The tank: a water column `width` wide and `height` high at the left end of a dry tank
// `tank_length` long (x along the tank, the last axis up; in 3D y across, the tank `depth`
// wide). The walls are layers of rigid nodes on a lattice of spacing h: the floor, the left
// wall and the far wall of kind `wall_kind` (the no-slip `wall` of the 2D cases by default),
// and in 3D the two side walls y = 0 and y = depth, free-slip, so that the 3D flow is the 2D
// one extruded (the 3D case of issue 3). The top is open up to `wall_height`. Only nodes are
// built: the first remesh of the run connects them (Delaunay + alpha shape), like the mesh of
// `slidewave prep`, which is also replaced by the first remesh.
//
// The surge front is the largest x of the fluid nodes that are in an element (isolated
// droplets ahead of the front do not count), as `extent.x_max` of run/monitors.h5.
#pragma once

#include "solver/materials/material.hpp"
#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"
#include "../../unit/solver/column_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace slidewave::solver::testing {

struct DamBreakTank {
  double width = 0.05715;         // column width a (m): Martin & Moyce's 2.25 in
  double height = 2 * 0.05715;    // column height (m)
  double tank_length = 5 * 0.05715;
  double wall_height = 3 * 0.05715;
  double depth = 0.05715;         // 3D only: the tank's width across (y)
  double spacing = 0.05715 / 10;  // lattice spacing h
  NodeKind wall_kind = NodeKind::rigid_noslip;  // floor, left and far walls
};

struct DamBreakRun {
  double end_T = 3.0;   // in T = t sqrt(2 g / width)
  double dt = 1.0e-3;
  int threads = 0;
};

struct SurgeSample {
  double time = 0.0;
  double T = 0.0;              // t sqrt(2 g / a)
  double Z = 0.0;              // front / a
  double volume_change = 0.0;  // (V - V0) / V0, V0 the initial column
};

// The lattice axes: 0 along the tank, Dim - 1 up, 1 across in 3D.
template <int Dim>
std::array<int, Dim> lattice_counts(const DamBreakTank& tank, double h, bool whole_tank) {
  std::array<int, Dim> n{};
  n[0] = static_cast<int>(std::lround((whole_tank ? tank.tank_length : tank.width) / h));
  n[Dim - 1] = static_cast<int>(std::lround((whole_tank ? std::max(tank.wall_height, tank.height) : tank.height) / h));
  if constexpr (Dim == 3) n[1] = static_cast<int>(std::lround(tank.depth / h));
  return n;
}

template <int Dim>
ParticleMesh<Dim> make_dambreak_tank(const DamBreakTank& tank) {
  const double h = tank.spacing;
  const auto n_tank = lattice_counts<Dim>(tank, h, true);
  const auto n_column = lattice_counts<Dim>(tank, h, false);
  if (n_column[0] < 2 || n_column[Dim - 1] < 2 || n_tank[0] <= n_column[0])
    throw std::invalid_argument("make_dambreak_tank: the column needs 2 cells each way and a tank longer than it");
  // Spacing per axis so that the lattice hits the column's and the tank's edges exactly.
  Vec<Dim> step;
  step[0] = tank.width / n_column[0];
  step[Dim - 1] = tank.height / n_column[Dim - 1];
  if constexpr (Dim == 3) step[1] = tank.depth / n_tank[1];

  ParticleMesh<Dim> mesh;
  std::array<int, Dim> index{};
  for (;;) {
    Vec<Dim> x, normal{};
    for (int d = 0; d < Dim; ++d) x[d] = index[d] * step[d];
    // Beyond the column the tank continues with the lattice spacing up to its length.
    if (index[0] == n_tank[0]) x[0] = tank.tank_length;
    int walls = 0;
    bool slip_side = false;
    auto on_wall = [&](int axis, double sign) {
      ++walls;
      normal = {};
      normal[axis] = sign;
    };
    if (index[Dim - 1] == 0) on_wall(Dim - 1, -1.0);
    if (index[0] == 0) on_wall(0, -1.0);
    if (index[0] == n_tank[0]) on_wall(0, 1.0);
    if constexpr (Dim == 3) {
      if (index[1] == 0 || index[1] == n_tank[1]) {
        on_wall(1, index[1] == 0 ? -1.0 : 1.0);
        slip_side = true;
      }
    }
    const bool in_column = index[0] <= n_column[0] && index[Dim - 1] <= n_column[Dim - 1];
    if (walls > 0 || in_column) {
      NodeKind kind = NodeKind::fluid;
      // Where two walls meet a node has no single normal: it holds the fluid both ways.
      if (walls > 1)
        kind = NodeKind::rigid_noslip;
      else if (walls == 1)
        kind = slip_side ? NodeKind::rigid_slip : tank.wall_kind;
      add_node<Dim>(mesh, x, kind, walls == 1 ? normal : Vec<Dim>{}, h);
    }
    int d = 0;
    while (d < Dim && ++index[d] > n_tank[d]) index[d++] = 0;
    if (d == Dim) break;
  }
  mesh.material_names = {"water"};
  return mesh;
}

template <int Dim>
double surge_front(const ParticleMesh<Dim>& mesh) {
  double front = 0.0;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.kind[i] == NodeKind::fluid && !mesh.nodes.isolated[i]) front = std::max(front, mesh.nodes.x[i][0]);
  return front;
}

// Runs the dam break to end_T with remeshing every step (default RemeshSettings, as
// `slidewave run`, with the column's volume as the first remesh's target) and returns one sample per step. SLIDEWAVE_VERBOSE=1 prints each step.
template <int Dim>
std::vector<SurgeSample> run_dambreak_tank(const DamBreakTank& tank, const DamBreakRun& run) {
  SchemeSettings<Dim> scheme;
  scheme.gravity[Dim - 1] = -9.81;
  TimeSettings time;
  const double time_scale = std::sqrt(2.0 * 9.81 / tank.width);
  time.end_time = run.end_T / time_scale;
  time.dt = run.dt;
  time.threads = run.threads;
  const double volume0 = tank.width * tank.height * (Dim == 3 ? tank.depth : 1.0);
  // The tank is nodes only: the column's volume is the first remesh's target (remesh.hpp).
  RemeshSettings remesh_settings;
  remesh_settings.initial_volume = {volume0};
  PfemSimulation<Dim> simulation(make_dambreak_tank<Dim>(tank), water_table(), scheme, time,
                                 [remesh_settings](ParticleMesh<Dim>& m) { remesh<Dim>(m, remesh_settings); });
  std::vector<SurgeSample> samples;
  simulation.run([&](const StepReport& report, const ParticleMesh<Dim>& m) {
    SurgeSample s;
    s.time = report.time;
    s.T = report.time * time_scale;
    s.Z = surge_front(m) / tank.width;
    s.volume_change = (report.volume_per_material[0] - volume0) / volume0;
    samples.push_back(s);
    if (std::getenv("SLIDEWAVE_VERBOSE"))
      std::fprintf(stderr, "%dD step %ld T %.3f dt %.2g it %d cut %d Z %.3f dV %+.2e nodes %zu elements %zu\n", Dim,
                   report.step, s.T, report.dt, report.scheme.iterations, report.cutbacks, s.Z, s.volume_change,
                   report.node_count, report.element_count);
    return true;
  });
  return samples;
}

// A digitized front: rows of T and Z from a CSV with a header naming the columns ('#'
// comments). With `series`, only the rows whose `case` column is that series.
inline std::vector<std::pair<double, double>> read_front_series(const std::string& path, const std::string& series = {}) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::string> header;
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string f; std::getline(stream, f, ',');) fields.push_back(f);
    if (header.empty()) {
      header = fields;
      continue;
    }
    auto field = [&](const std::string& name) -> std::string {
      const auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end()) throw std::runtime_error(path + ": no column " + name);
      return fields.at(static_cast<std::size_t>(it - header.begin()));
    };
    if (!series.empty() && field("case") != series) continue;
    rows.emplace_back(std::stod(field("T")), std::stod(field("Z")));
  }
  return rows;
}

// Z of the run at T, interpolated linearly between steps (NaN outside the run).
inline double surge_at(const std::vector<SurgeSample>& samples, double T) {
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].T >= T) {
      const auto& a = samples[k - 1];
      const auto& b = samples[k];
      return a.Z + (T - a.T) / (b.T - a.T) * (b.Z - a.Z);
    }
  return std::nan("");
}

inline double max_volume_change(const std::vector<SurgeSample>& samples, double until_T) {
  double worst = 0.0;
  for (const auto& s : samples)
    if (s.T <= until_T) worst = std::max(worst, std::abs(s.volume_change));
  return worst;
}

}  // namespace slidewave::solver::testing
