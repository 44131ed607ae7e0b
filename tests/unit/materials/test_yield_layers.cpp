// Yield-stress layers on a slope in the full two-step scheme (coarse, for CI):
//   - a Bingham layer thinner than h_c = tau0 / (rho g sin theta) stays put;
//   - one 1.5 h_c thick flows, and in its middle the velocity profile and the plug match
//     the analytic film solution (analytic_benchmarks.md: Bingham film on an incline);
//   - a frictional block (phi = 40 deg) on a 35 deg slope with basal friction 20 deg
//     accelerates at g (sin theta - cos theta tan phi_b); with basal friction 40 deg it
//     does not slide on its base.
// Infinite layer: the flowing cases are translation-invariant along the slope, so after
// every step the nodes are put back where they were (velocity and pressure kept: the mesh
// acts as a fixed grid) and the end zones are slaved to the middle column (InfiniteLayer),
// no remeshing needed. The Lagrangian versions with free ends and remeshing are the cases
// in cases/bingham-incline and cases/sliding-block.
#include "layer_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace slidewave::solver {
namespace {

constexpr double g = 9.81;
constexpr double deg = std::numbers::pi / 180.0;

MaterialTable one_material(const Material& material) {
  MaterialTable table;
  table.materials.push_back(material);
  return table;
}

struct RunSummary {
  double max_speed = 0.0;     // over all fluid nodes and steps
  double volume_change = 0.0; // max |V - V0| / V0
  long steps = 0;
  int max_iterations = 0;
};

// An infinite layer emulated on the frozen mesh of a finite one: after every step the
// nodes go back to their place, and the nodes of the end zones (within `end_zone` of either
// end) take the velocity, acceleration and pressure of the node of the same row in the
// middle column. The free end faces can then neither pull (a Bingham plug transmits the
// tension of a faster downstream end and yields early) nor push the middle.
struct InfiniteLayer {
  const testing::Layer* layer = nullptr;
  int end_columns = 0;
  void apply(ParticleMesh<2>& mesh, const std::vector<Vec<2>>& x0) const {
    auto& n = mesh.nodes;
    n.x = x0;
    const int mid = layer->nx / 2;
    for (int j = 1; j <= layer->ny; ++j) {
      const auto source = static_cast<std::size_t>(layer->node(mid, j));
      for (int i = 0; i <= layer->nx; ++i) {
        if (i >= end_columns && i <= layer->nx - end_columns) continue;
        const auto target = static_cast<std::size_t>(layer->node(i, j));
        n.v[target] = n.v[source];
        n.a[target] = n.a[source];
        n.p[target] = n.p[source];
        n.p_rate[target] = n.p_rate[source];
      }
    }
  }
};

// Steps the simulation to end_time; calls `sample(time, mesh)` after every step.
template <typename Sample>
RunSummary run(PfemSimulation<2>& simulation, double end_time, const InfiniteLayer* infinite, Sample&& sample) {
  RunSummary summary;
  const auto x0 = simulation.mesh().nodes.x;
  const double volume0 = simulation.volume_per_material()[0];
  while (simulation.time() < end_time - 1e-12) {
    const auto report = simulation.step();
    if (infinite) infinite->apply(simulation.mesh(), x0);
    summary.max_speed = std::max(summary.max_speed, report.max_speed);
    summary.volume_change =
        std::max(summary.volume_change, std::abs(simulation.volume_per_material()[0] - volume0) / volume0);
    summary.steps = report.step;
    summary.max_iterations = std::max(summary.max_iterations, report.scheme.iterations);
    sample(simulation.time(), simulation.mesh());
    if (std::getenv("SLIDEWAVE_TEST_VERBOSE"))
      std::printf("  t %.4f dt %.2e it %d cut %d e_v %.2e e_p %.2e max speed %.4g\n", report.time, report.dt,
                  report.scheme.iterations, report.cutbacks, report.scheme.velocity_error, report.scheme.pressure_error,
                  report.max_speed);
  }
  return summary;
}

// A layer of `material` on a slope of `slope_degrees`, at lithostatic rest.
testing::Layer layer_at_rest(const testing::LayerSpec& spec, const Material& material, double slope_degrees) {
  auto layer = testing::make_layer(spec);
  const auto gravity = testing::tilted_gravity(slope_degrees);
  testing::set_lithostatic_pressure(layer.mesh, material.density, gravity, spec.thickness);
  return layer;
}

// The simulation of that layer to `end_time`, without remeshing (the layers keep their mesh).
PfemSimulation<2> simulation_of(const testing::Layer& layer, const Material& material, double slope_degrees,
                                double end_time) {
  TimeSettings time;
  time.threads = 1;  // coarse meshes: serial is fastest (no OpenMP barriers on a shared machine)
  time.dt = 5.0e-3;
  time.end_time = end_time;
  const auto scheme = testing::yield_scheme(testing::tilted_gravity(slope_degrees));
  return PfemSimulation<2>(layer.mesh, one_material(material), scheme, time);
}

// Along-slope velocity of the column of nodes at x = x_mid (mean of the nodes within half
// a spacing), per row j.
std::vector<double> column_velocity(const testing::Layer& layer, const ParticleMesh<2>& mesh, int i_mid) {
  std::vector<double> u(static_cast<std::size_t>(layer.ny + 1), 0.0);
  for (int j = 0; j <= layer.ny; ++j) {
    double sum = 0.0;
    for (int di = -2; di <= 2; ++di) sum += mesh.nodes.v[static_cast<std::size_t>(layer.node(i_mid + di, j))][0];
    u[static_cast<std::size_t>(j)] = sum / 5.0;
  }
  return u;
}

// Bingham mud: rho 1800, tau0 1000 Pa, mu 50 Pa s, m 1e4 1/s, on a 30 deg slope:
// h_c = tau0 / (rho g sin theta) = 0.1133 m.
Material mud() {
  Material material;
  material.name = "mud";
  material.model = MaterialModel::bingham;
  material.density = 1800.0;
  material.viscosity = 50.0;
  material.yield_stress = 1000.0;
  material.regularization = 1.0e4;
  material.bulk_modulus = 1.0e8;
  return material;
}
constexpr double mud_slope = 30.0;

TEST(BinghamIncline, LayerThinnerThanCriticalStaysPut) {
  const auto material = mud();
  const double h_c = material.yield_stress / (material.density * g * std::sin(mud_slope * deg));
  testing::LayerSpec spec;
  spec.thickness = 0.8 * h_c;
  spec.spacing = spec.thickness / 6.0;
  spec.length = 12.0 * spec.thickness;
  const auto layer = layer_at_rest(spec, material, mud_slope);
  constexpr double end_time = 0.3;
  auto simulation = simulation_of(layer, material, mud_slope, end_time);
  // The layer away from its ends (more than 3 thicknesses): the free end faces of a finite
  // layer are not part of the infinite-slope problem, and the downstream one (a cliff
  // leaning 30 deg forward) may creep locally.
  double middle_speed = 0.0;
  const auto summary = run(simulation, end_time, nullptr, [&](double, const ParticleMesh<2>& mesh) {
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
      const double x = mesh.nodes.x[i][0];
      if (x < 3.0 * spec.thickness || x > spec.length - 3.0 * spec.thickness) continue;
      middle_speed = std::max(middle_speed, std::hypot(mesh.nodes.v[i][0], mesh.nodes.v[i][1]));
    }
  });
  // Newtonian speed scale of the same layer: surface speed rho g sin(theta) H^2 / (2 mu).
  const double newtonian = material.density * g * std::sin(mud_slope * deg) * spec.thickness * spec.thickness /
                           (2.0 * material.viscosity);
  std::printf("Bingham 0.8 h_c: max speed in the middle %.3g m/s = %.3g of the Newtonian scale %.3g m/s "
              "(anywhere, ends included: %.3g m/s); volume change %.2e; %ld steps, <= %d iterations\n",
              middle_speed, middle_speed / newtonian, newtonian, summary.max_speed, summary.volume_change,
              summary.steps, summary.max_iterations);
  EXPECT_LT(middle_speed, 0.01 * newtonian);
  EXPECT_LT(summary.volume_change, 0.02);
}

TEST(BinghamIncline, LayerOfOneAndAHalfCriticalFlowsWithTheFilmProfile) {
  const auto material = mud();
  const double sin_theta = std::sin(mud_slope * deg);
  const double h_c = material.yield_stress / (material.density * g * sin_theta);
  testing::LayerSpec spec;
  spec.thickness = 1.5 * h_c;
  spec.spacing = spec.thickness / 8.0;
  spec.length = 4.0 * spec.thickness;
  const auto layer = layer_at_rest(spec, material, mud_slope);
  constexpr double end_time = 0.8;
  auto simulation = simulation_of(layer, material, mud_slope, end_time);
  const InfiniteLayer infinite{&layer, layer.nx / 4};
  const auto summary = run(simulation, end_time, &infinite, [](double, const ParticleMesh<2>&) {});
  // Film solution: yield surface y0 = H - h_c; below it mu du/dy = rho g sin(theta)(y0 - y).
  const double H = spec.thickness, y0 = H - h_c;
  const double G = material.density * g * sin_theta / material.viscosity;
  auto analytic = [&](double y) { return y < y0 ? G * (y0 * y - 0.5 * y * y) : 0.5 * G * y0 * y0; };
  const auto u = column_velocity(layer, simulation.mesh(), layer.nx / 2);
  const double plug = analytic(H);
  double max_error = 0.0, plug_error = 0.0;
  for (int j = 0; j <= layer.ny; ++j) {
    const double y = simulation.mesh().nodes.x[static_cast<std::size_t>(layer.node(layer.nx / 2, j))][1];
    const double error = std::abs(u[static_cast<std::size_t>(j)] - analytic(y)) / plug;
    std::printf("  y %.4f  u %.4f  analytic %.4f\n", y, u[static_cast<std::size_t>(j)], analytic(y));
    max_error = std::max(max_error, error);
    if (y > y0) plug_error = std::max(plug_error, error);
  }
  // Where the plug starts: the first row whose velocity is within 1% of the surface one.
  double plug_start = H;
  for (int j = layer.ny; j >= 0; --j) {
    if (std::abs(u[static_cast<std::size_t>(j)] - u.back()) > 0.01 * u.back()) break;
    plug_start = simulation.mesh().nodes.x[static_cast<std::size_t>(layer.node(layer.nx / 2, j))][1];
  }
  std::printf("Bingham 1.5 h_c: plug speed %.4f m/s (analytic %.4f), max profile error %.3g of the plug speed, "
              "plug from y = %.4f (analytic %.4f), %ld steps, <= %d iterations\n",
              u.back(), plug, max_error, plug_start, y0, summary.steps, summary.max_iterations);
  EXPECT_LT(max_error, 0.10);
  EXPECT_LT(plug_error, 0.10);
  EXPECT_NEAR(plug_start, y0, 0.10 * H + spec.spacing);
}

Material gravel(double basal_degrees, bool basal_plane = false) {
  Material material;
  material.basal_plane = basal_plane;
  material.name = "gravel";
  material.model = MaterialModel::frictional_viscoplastic;
  material.density = 1620.0;
  material.viscosity = 0.0;
  material.friction_angle = 40.0 * deg;
  material.basal_friction_angle = basal_degrees * deg;
  material.regularization = 1.0e3;
  material.bulk_modulus = 1.0e8;
  return material;
}
constexpr double block_slope = 35.0;

struct BlockOutcome {
  std::vector<double> time, speed;  // mean along-slope speed of the middle of the block
  double middle_max_speed = 0.0;    // max |v| over the nodes of the middle columns
  double basal_max_speed = 0.0;     // max |v| of the middle columns' first row above the bed
  RunSummary summary;
};

BlockOutcome slide_block(double basal_degrees, double end_time, double spacing = 0.0125, bool basal_plane = false) {
  testing::LayerSpec spec;
  spec.thickness = 0.1;
  spec.spacing = spacing;
  spec.length = 0.4;
  const auto material = gravel(basal_degrees, basal_plane);
  const auto layer = layer_at_rest(spec, material, block_slope);
  auto simulation = simulation_of(layer, material, block_slope, end_time);
  BlockOutcome outcome;
  const InfiniteLayer infinite{&layer, layer.nx / 4};
  outcome.summary = run(simulation, end_time, &infinite, [&](double t, const ParticleMesh<2>& mesh) {
    double sum = 0.0;
    int count = 0;
    for (int j = 1; j <= layer.ny; ++j)
      for (int i = layer.nx / 2 - 2; i <= layer.nx / 2 + 2; ++i) {
        const auto& v = mesh.nodes.v[static_cast<std::size_t>(layer.node(i, j))];
        sum += v[0];
        ++count;
        outcome.middle_max_speed = std::max(outcome.middle_max_speed, std::hypot(v[0], v[1]));
        if (j == 1) outcome.basal_max_speed = std::max(outcome.basal_max_speed, std::hypot(v[0], v[1]));
      }
    outcome.time.push_back(t);
    outcome.speed.push_back(sum / count);
  });
  return outcome;
}

// Least-squares slope of speed over time.
double fitted_acceleration(const std::vector<double>& t, const std::vector<double>& v) {
  double st = 0, sv = 0, stt = 0, stv = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sv += v[k];
    stt += t[k] * t[k];
    stv += t[k] * v[k];
  }
  return (n * stv - st * sv) / (n * stt - st * st);
}

TEST(SlidingBlock, AcceleratesAtTheBasalFrictionRate) {
  const auto outcome = slide_block(20.0, 1.0);
  const double theta = block_slope * deg;
  const double expected = g * (std::sin(theta) - std::cos(theta) * std::tan(20.0 * deg));
  const double a = fitted_acceleration(outcome.time, outcome.speed);
  std::printf("block basal 20 deg: acceleration %.4f m/s2, expected %.4f (error %.3g); speed at 1 s %.3f m/s; "
              "%ld steps, <= %d iterations\n",
              a, expected, std::abs(a - expected) / expected, outcome.speed.back(), outcome.summary.steps,
              outcome.summary.max_iterations);
  EXPECT_NEAR(a, expected, 0.10 * expected);
  EXPECT_NEAR(outcome.speed.back(), expected * outcome.time.back(), 0.10 * expected * outcome.time.back());
}

// Four elements through the block: the no-slip bed nodes keep the lumped share of the basal
// layer's mass, 1/8 of the block's here, and its weight goes into the bed. The basal friction
// must then be that of the moving mass only, which the element mean pressure of the basal
// elements gives (materials/material.hpp, basal_yield_pressure); the bed nodes' contact
// pressure (half of it in the weighted yield pressure of the other elements) charges the
// moving nodes with the friction of the whole block (measured: 2.52 m/s2, -6.6%; with the
// mean, +1.7%).
TEST(SlidingBlock, BasalFrictionCarriesOnlyTheMovingMassOnACoarseMesh) {
  const auto outcome = slide_block(20.0, 0.6, 0.025);
  const double theta = block_slope * deg;
  const double expected = g * (std::sin(theta) - std::cos(theta) * std::tan(20.0 * deg));
  const double a = fitted_acceleration(outcome.time, outcome.speed);
  std::printf("block basal 20 deg, h = H/4: acceleration %.4f m/s2, expected %.4f (error %.3g)\n", a, expected,
              (a - expected) / expected);
  EXPECT_NEAR(a, expected, 0.03 * expected);
}

// The same block with the basal strength on the bed's plane only (Material::basal_plane): the
// bottom row shears parallel to the bed, so it slides at the same rate, on the coarse mesh too
// (its elements are a quarter of the block: the mesh the plane rule is for).
TEST(SlidingBlock, PlaneRuleSlidesAtTheBasalFrictionRateOnACoarseMesh) {
  const auto outcome = slide_block(20.0, 0.6, 0.025, true);
  const double theta = block_slope * deg;
  const double expected = g * (std::sin(theta) - std::cos(theta) * std::tan(20.0 * deg));
  const double a = fitted_acceleration(outcome.time, outcome.speed);
  std::printf("block basal 20 deg on the bed's plane, h = H/4: acceleration %.4f m/s2, expected %.4f (error %.3g)\n", a,
              expected, (a - expected) / expected);
  EXPECT_NEAR(a, expected, 0.03 * expected);
}

TEST(SlidingBlock, StaysPutWhenTheBasalAngleExceedsTheSlope) {
  const auto outcome = slide_block(40.0, 0.5);
  const double theta = block_slope * deg;
  // Scale: what the block would reach with basal friction 20 deg in the same time.
  const double reference = g * (std::sin(theta) - std::cos(theta) * std::tan(20.0 * deg)) * 0.5;
  std::printf("block basal 40 deg: basal slip speed %.3g m/s (%.3g of reference); ", outcome.basal_max_speed,
              outcome.basal_max_speed / reference);
  std::printf("block basal 40 deg: max speed in the middle %.3g m/s (%.3g of the 20-deg block's speed at 0.5 s; "
              "anywhere, slaved end zones before their reset included: %.3g m/s); %ld steps, <= %d iterations\n",
              outcome.middle_max_speed, outcome.middle_max_speed / reference, outcome.summary.max_speed,
              outcome.summary.steps, outcome.summary.max_iterations);
  // The block does not slide on its base. Known defect, not asserted: the top row of
  // elements of a cohesionless material creeps (~0.1 m/s here): an element with two nodes on
  // the free surface (p = 0) has a mean pressure of a third of its depth while it carries
  // the shear of about half of it, so its yield stress is ~1.5 times too low.
  EXPECT_LT(outcome.basal_max_speed, 0.01 * reference);
}

}  // namespace
}  // namespace slidewave::solver
