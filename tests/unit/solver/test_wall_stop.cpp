// A fluid node reaching a wall within a step is stopped there by the scheme itself
// (two_step_scheme.cpp, stop_at_walls), so that the step keeps the fluid's volume: the rest
// of the fluid takes what the wall holds back.
//
// A block of water, no gravity, moving at 1 m/s towards a wall face that no element joins it
// to (as where the alpha shape leaves an opening between 60 m water and 120 m terrain, or
// where a surface node runs up a flank: cases/vajont/README.md, session 8). Without the
// contact within the step the front nodes went through the face and the driver's contact
// pass put them back after the step: the volume of their elements beyond the face was lost
// at every step (the Vajont demo's steps lost 46 % of the lake that way over the 100 s).
#include "column_meshes.hpp"
#include "solver/fem/element_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slidewave::solver {
namespace {

constexpr double speed = 1.0;  // m/s towards the wall (+x)
constexpr double degree = 3.14159265358979323846 / 180.0;

struct Impact {
  double volume_change = 0.0;    // (V(end) - V0) / V0
  double worst_step = 0.0;       // max over steps of |V - V_previous| / V0
  double deepest = 0.0;          // smallest distance of a fluid node off the wall's plane, fluid side positive
  std::size_t stopped = 0;       // node-steps stopped by the scheme
  std::size_t put_back = 0;      // node-steps put back by the driver's contact pass
  long steps = 0, cutbacks = 0;
  double momentum_ratio = 0.0;   // x-momentum at the end / at the start
};

// Every node of the lattice fluid, moving at `speed` along x.
template <int Dim>
void make_free_block(ParticleMesh<Dim>& mesh) {
  auto& nodes = mesh.nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes.kind[i] = NodeKind::fluid;
    nodes.group[i] = BoundaryGroup::none;
    nodes.normal[i] = Vec<Dim>{};
    nodes.material[i] = 0;
    nodes.v[i] = Vec<Dim>{};
    nodes.v[i][0] = speed;
    nodes.v_old[i] = nodes.v[i];
  }
}

// The wall: a plane through (x0, 0) rising at `angle` from the horizontal towards +x (90 deg:
// vertical), as faces reaching 1 m on either side of that line; the fluid is on the side of
// the normal (-sin, cos) (x and the vertical, the last coordinate).
template <int Dim>
double off_wall(const Vec<Dim>& x, double x0, double angle) {
  return -(x[0] - x0) * std::sin(angle) + x[Dim - 1] * std::cos(angle);
}

template <int Dim>
Impact hit_the_wall(ParticleMesh<Dim> mesh, double x0, double angle, bool stop_at_walls, double dt, int steps) {
  SchemeSettings<Dim> scheme;  // no gravity
  scheme.stop_at_walls = stop_at_walls;
  TimeSettings time;
  time.end_time = dt * steps;
  time.dt = dt;
  PfemSimulation<Dim> simulation(std::move(mesh), testing::water_table(), scheme, time, {});
  const double volume0 = simulation.volume_per_material()[0];
  const auto momentum = [&](const ParticleMesh<Dim>& m) {
    double sum = 0.0;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      sum += simulation.scheme().nodal_mass()[i] * m.nodes.v[i][0];
    return sum;
  };
  Impact impact;
  impact.deepest = 1.0e300;
  double previous = volume0, momentum0 = -1.0;
  simulation.run([&](const StepReport& report, const ParticleMesh<Dim>& m) {
    if (momentum0 < 0.0) momentum0 = speed * 1000.0 * volume0;
    const double volume = report.volume_per_material[0];
    impact.worst_step = std::max(impact.worst_step, std::abs(volume - previous) / volume0);
    impact.volume_change = (volume - volume0) / volume0;
    previous = volume;
    impact.stopped += report.scheme.wall_contacts;
    impact.put_back += report.wall_contacts;
    impact.steps = report.step;
    impact.cutbacks += report.cutbacks;
    impact.momentum_ratio = momentum(m) / momentum0;
    for (std::size_t i = 0; i < m.nodes.size(); ++i) impact.deepest = std::min(impact.deepest, off_wall<Dim>(m.nodes.x[i], x0, angle));
    return true;
  });
  std::printf("%dD block at %.2g m/s into a wall at %.0f deg %s the contact in the step: volume %+.3e (worst step %.2e), "
              "deepest node %+.2e m off the wall, %zu node-steps stopped in the step, %zu put back after it, x-momentum %.3f "
              "of the start, %ld steps, %ld cut-backs\n",
              Dim, speed, angle / degree, stop_at_walls ? "with" : "without", impact.volume_change, impact.worst_step, impact.deepest,
              impact.stopped, impact.put_back, impact.momentum_ratio, impact.steps, impact.cutbacks);
  return impact;
}

Vec<2> along_wall(double angle) { return {std::cos(angle), std::sin(angle)}; }

// 2D: a block 0.2 m x 0.1 m (h = 2.5 cm), its bottom front corner 0.1 h from the wall, dt =
// 7.5 ms (0.3 h a step at 1 m/s).
ParticleMesh<2> block_2d(double angle, double& x0) {
  testing::ColumnSpec spec;
  spec.width = 0.2;
  spec.height = 0.1;
  spec.spacing = 0.025;
  auto mesh = testing::make_column_2d(spec);
  make_free_block<2>(mesh);
  x0 = spec.width + 0.1 * spec.spacing;
  const auto t = along_wall(angle);
  mesh.walls.corners.push_back({Vec<2>{x0 - t[0], -t[1]}, Vec<2>{x0 + t[0], t[1]}});
  return mesh;
}

// 3D: a block 0.2 x 0.1 x 0.1 m (h = 2.5 cm), the same wall across y.
ParticleMesh<3> block_3d(double angle, double& x0) {
  testing::ColumnSpec spec;
  spec.width = 0.2;
  spec.depth = 0.1;
  spec.height = 0.1;
  spec.spacing = 0.025;
  auto mesh = testing::make_column_3d(spec);
  make_free_block<3>(mesh);
  x0 = spec.width + 0.1 * spec.spacing;
  const auto t = along_wall(angle);
  const Vec<3> low_a{x0 - t[0], -1.0, -t[1]}, low_b{x0 - t[0], 2.0, -t[1]};
  const Vec<3> high_a{x0 + t[0], -1.0, t[1]}, high_b{x0 + t[0], 2.0, t[1]};
  mesh.walls.corners.push_back({low_a, low_b, high_a});
  mesh.walls.corners.push_back({low_b, high_b, high_a});
  return mesh;
}

// The bounds: the loss with the contact in the step at most a quarter of the loss without, and
// at most 2 % (a vertical wall: the whole front stops within a step, the impact's pressure at
// the stopped nodes' neighbours drains some through the free surface) or 0.5 % (a 30 deg slope
// the front runs up). Measured: see the printout.
template <int Dim>
void expect_kept(const Impact& without, const Impact& with, double angle) {
  const double bound = angle > 80.0 * degree ? 0.02 : 0.005;
  EXPECT_LT(without.volume_change, -0.005) << "the contact pass alone lost little: the test lost its point";
  EXPECT_GT(with.stopped, 0u);
  EXPECT_GT(with.deepest, 0.0) << "a node went through the wall";
  EXPECT_LT(std::abs(with.volume_change), 0.25 * std::abs(without.volume_change));
  EXPECT_LT(std::abs(with.volume_change), bound);
}

// 2D: 6 steps of 0.4 h (the front 2.3 h past the wall without any contact).
TEST(WallStop, Block2dKeepsItsVolumeAgainstAWall) {
  for (const double angle : {90.0 * degree, 30.0 * degree}) {
    double x0 = 0.0;
    const auto mesh = block_2d(angle, x0);
    const auto without = hit_the_wall<2>(mesh, x0, angle, false, 0.0075, 6);
    const auto with = hit_the_wall<2>(mesh, x0, angle, true, 0.0075, 6);
    expect_kept<2>(without, with, angle);
  }
}

// 3D: 3 steps (the squeezed lattice of a 90 deg impact inverts an element at the fourth).
TEST(WallStop, Block3dKeepsItsVolumeAgainstAWall) {
  for (const double angle : {90.0 * degree, 30.0 * degree}) {
    double x0 = 0.0;
    const auto mesh = block_3d(angle, x0);
    const auto without = hit_the_wall<3>(mesh, x0, angle, false, 0.0075, 3);
    const auto with = hit_the_wall<3>(mesh, x0, angle, true, 0.0075, 3);
    expect_kept<3>(without, with, angle);
  }
}

}  // namespace
}  // namespace slidewave::solver
