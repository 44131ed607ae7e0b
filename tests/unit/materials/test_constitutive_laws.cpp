// The laws of the paper's Sec. 2.2 against their closed forms: Eq. 9's simple-shear stress
// mu |g| + tau_0 (1 - exp(-m |g|)) for every m, its limits (m -> inf: Bingham; |g| -> 0:
// mu + m tau_0), Eq. 10's pressure dependence (compression only), the basal angle, the
// cap inside the FIC tau, the Picard update and the case-file conversion (degrees).
#include "solver/materials/material.hpp"
#include "solver/materials/material_config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace slidewave::solver {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

Material bingham(double tau0, double mu, double m) {
  Material material;
  material.model = MaterialModel::bingham;
  material.yield_stress = tau0;
  material.viscosity = mu;
  material.regularization = m;
  return material;
}

Material frictional(double c, double phi_deg, double basal_deg, double m) {
  Material material;
  material.model = MaterialModel::frictional_viscoplastic;
  material.viscosity = 0.0;
  material.cohesion = c;
  material.friction_angle = phi_deg * deg;
  material.basal_friction_angle = basal_deg < 0.0 ? -1.0 : basal_deg * deg;
  material.regularization = m;
  return material;
}

// Shear stress of simple shear u(y): |g| = |du/dy| and tau_xy = mu_bar |g|.
double shear_stress(const Material& material, double rate, double pressure = 0.0, bool basal = false) {
  return apparent_viscosity(material, {rate, pressure, basal}) * rate;
}

TEST(Newtonian, ApparentViscosityIsTheViscosityWhateverTheState) {
  Material water;
  water.viscosity = 1.0e-3;
  for (double rate : {0.0, 1e-9, 1.0, 1e6})
    for (double p : {-1e5, 0.0, 1e7}) EXPECT_DOUBLE_EQ(apparent_viscosity(water, {rate, p, true}), 1.0e-3);
  EXPECT_DOUBLE_EQ(yield_stress(water, 1e7, false), 0.0);
}

TEST(Bingham, SimpleShearStressIsTheClosedFormOfEq9) {
  // tau = mu |g| + tau0 (1 - exp(-m |g|)) over nine decades of rate and three m.
  for (double m : {10.0, 1000.0, 1.0e5}) {
    const auto material = bingham(200.0, 0.5, m);
    for (double rate = 1e-7; rate < 1e3; rate *= 3.7) {
      const double expected = 0.5 * rate + 200.0 * (1.0 - std::exp(-m * rate));
      EXPECT_NEAR(shear_stress(material, rate), expected, 1e-9 * expected) << "m " << m << " rate " << rate;
    }
  }
}

TEST(Bingham, TendsToTheIdealBinghamLawAsMGrows) {
  // For a fixed rate the regularization error tau0 exp(-m |g|) vanishes as m -> inf, and
  // below the yield stress the rate that carries a given stress vanishes like 1/m.
  const double tau0 = 100.0, mu = 10.0, rate = 0.01;
  double previous_error = 1e300;
  for (double m : {1e2, 3e2, 1e3, 2e3}) {
    const double error = std::abs(shear_stress(bingham(tau0, mu, m), rate) - (tau0 + mu * rate));
    EXPECT_LT(error, previous_error);
    EXPECT_NEAR(error, tau0 * std::exp(-m * rate), 1e-9 * tau0);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-8 * tau0);  // m |g| = 20
  // Stress 0.5 tau0 (below yield, mu ~ 0): the creeping rate is -ln(0.5)/m.
  for (double m : {1e2, 1e4}) {
    const auto material = bingham(tau0, 0.0, m);
    const double creep = std::log(2.0) / m;
    EXPECT_NEAR(shear_stress(material, creep), 0.5 * tau0, 1e-9 * tau0);
  }
}

TEST(Bingham, AtRestTheViscosityIsFiniteAndContinuous) {
  const auto material = bingham(200.0, 1.0e-3, 1000.0);
  const double at_rest = 1.0e-3 + 1000.0 * 200.0;
  EXPECT_DOUBLE_EQ(apparent_viscosity(material, {0.0, 0.0, false}), at_rest);
  // Both sides of the series/exact switch at m |g| = 1e-8 follow the Taylor expansion
  // mu + m tau0 (1 - x/2 + x^2/6), x = m |g|, to rounding.
  for (double rate : {0.99e-11, 1.01e-11, 1e-10}) {
    const double x = 1000.0 * rate;
    const double taylor = 1.0e-3 + 1000.0 * 200.0 * (1.0 - x / 2.0 + x * x / 6.0);
    EXPECT_NEAR(apparent_viscosity(material, {rate, 0.0, false}), taylor, 1e-12 * at_rest) << rate;
  }
  // mu_bar decreases and the stress increases with the rate: one stress per rate.
  double previous_mu = 1e300, previous_stress = -1.0;
  for (double rate = 1e-9; rate < 1e4; rate *= 2.0) {
    const double mu_bar = apparent_viscosity(material, {rate, 0.0, false});
    EXPECT_LT(mu_bar, previous_mu);
    EXPECT_GT(mu_bar * rate, previous_stress);
    previous_mu = mu_bar;
    previous_stress = mu_bar * rate;
  }
}

TEST(Frictional, YieldStressIsCohesionPlusPressureTimesTanPhi) {
  const auto slide = frictional(1000.0, 34.0, 11.0, 1e4);
  for (double p : {0.0, 1e3, 1e5, 1e7}) {
    EXPECT_NEAR(yield_stress(slide, p, false), 1000.0 + p * std::tan(34.0 * deg), 1e-9 * (1000.0 + p));
    EXPECT_NEAR(yield_stress(slide, p, true), 1000.0 + p * std::tan(11.0 * deg), 1e-9 * (1000.0 + p));
    // Eq. 11 in simple shear, yielded (m |g| = 1e4): the stress is the yield stress.
    EXPECT_NEAR(shear_stress(slide, 1.0, p), yield_stress(slide, p, false), 1e-9 * (1000.0 + p));
    EXPECT_NEAR(shear_stress(slide, 1.0, p, true), yield_stress(slide, p, true), 1e-9 * (1000.0 + p));
  }
}

TEST(Frictional, NoFrictionalStrengthInTension) {
  const auto cohesive = frictional(500.0, 40.0, -1.0, 1e3);
  const auto granular = frictional(0.0, 43.0, 24.0, 1e3);
  for (double p : {-1.0, -1e3, -1e6}) {
    EXPECT_DOUBLE_EQ(yield_stress(cohesive, p, false), 500.0);  // cohesion only
    EXPECT_DOUBLE_EQ(yield_stress(granular, p, true), 0.0);
    EXPECT_DOUBLE_EQ(apparent_viscosity(granular, {0.0, p, false}), 0.0);  // mu = 0: inviscid
  }
  // Continuous through p = 0.
  EXPECT_NEAR(yield_stress(granular, 1e-9, false), 0.0, 1e-9);
}

TEST(Frictional, BasalAngleOnlyOnBasalElementsAndOnlyWhenGiven) {
  const auto with_basal = frictional(0.0, 40.0, 20.0, 1e3);
  const auto without_basal = frictional(0.0, 40.0, -1.0, 1e3);
  const double p = 2.0e4;
  EXPECT_NEAR(yield_stress(with_basal, p, true) / yield_stress(with_basal, p, false),
              std::tan(20.0 * deg) / std::tan(40.0 * deg), 1e-12);
  EXPECT_DOUBLE_EQ(yield_stress(without_basal, p, true), yield_stress(without_basal, p, false));
  // A Bingham material has no friction: the basal flag changes nothing.
  const auto mud = bingham(100.0, 1.0, 1e3);
  EXPECT_DOUBLE_EQ(apparent_viscosity(mud, {0.5, p, true}), apparent_viscosity(mud, {0.5, p, false}));
}

// Vajont (paper Sec. 4.2): a rock mass of c = 1000 kPa on a failure surface of 11 deg and no
// cohesion. The basal cohesion replaces the body's on basal elements only; without it given
// the basal elements keep the body's cohesion (the cases measured before the key).
TEST(Frictional, BasalCohesionOnlyOnBasalElementsAndOnlyWhenGiven) {
  auto rock = frictional(1.0e6, 34.0, 11.0, 1e3);
  const double p = 3.9e6;  // 164 m of rock, the slide's mean thickness
  EXPECT_NEAR(yield_stress(rock, p, true), 1.0e6 + p * std::tan(11.0 * deg), 1e-6);
  rock.basal_cohesion = 0.0;
  EXPECT_NEAR(yield_stress(rock, p, true), p * std::tan(11.0 * deg), 1e-6);
  EXPECT_NEAR(yield_stress(rock, p, false), 1.0e6 + p * std::tan(34.0 * deg), 1e-6);
  EXPECT_NEAR(yield_stress(rock, 0.0, true), 0.0, 1e-12);  // a frictional contact holds nothing unloaded
}

// The failure surface as a plane of weakness (ViscosityContext::basal_shear_rate): in simple
// shear parallel to the surface the resolved shear rate is the element's equivalent rate, and
// the element takes the basal strength, as a weak element would; sheared across other planes
// (the slide's flanks, an extension along the slope, a compaction onto the surface) it keeps
// the body's. The 3D rates of a flow at constant volume never resolve to more than the
// equivalent rate on any plane.
TEST(BasalPlane, ResolvedShearRateOfSimpleShearExtensionAndFlankShear) {
  const Vec<3> up{0.0, 0.0, 1.0};
  std::array<std::array<double, 3>, 3> shear{};  // du/dz = 2: sliding over the surface
  shear[0][2] = 2.0;
  EXPECT_NEAR(plane_shear_rate<3>(shear, up), 2.0, 1e-12);
  std::array<std::array<double, 3>, 3> flank{};  // du/dy: one side faster than the other
  flank[0][1] = 2.0;
  EXPECT_NEAR(plane_shear_rate<3>(flank, up), 0.0, 1e-12);
  std::array<std::array<double, 3>, 3> stretch{};  // along the slope, thinning
  stretch[0][0] = 1.0;
  stretch[2][2] = -1.0;
  EXPECT_NEAR(plane_shear_rate<3>(stretch, up), 0.0, 1e-12);
  // A tilted surface: the shear of a flow parallel to it is again the whole rate.
  const double c = std::cos(30.0 * deg), s = std::sin(30.0 * deg);
  const Vec<2> n{-s, c};                          // normal of a 30 deg slope
  std::array<std::array<double, 2>, 2> slope{};  // v = 3 (n . x) t, t = (c, s)
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) slope[i][j] = 3.0 * (i == 0 ? c : s) * n[j];
  EXPECT_NEAR(plane_shear_rate<2>(slope, n), 3.0, 1e-12);
  // Random isochoric rates on a random plane: never above the equivalent rate.
  unsigned seed = 12345u;
  auto next = [&seed] {
    seed = seed * 1103515245u + 12345u;
    return static_cast<double>((seed >> 8) % 20001u) / 10000.0 - 1.0;
  };
  for (int k = 0; k < 200; ++k) {
    std::array<std::array<double, 3>, 3> L{};
    for (auto& row : L)
      for (auto& value : row) value = next();
    const double trace = (L[0][0] + L[1][1] + L[2][2]) / 3.0;
    for (int i = 0; i < 3; ++i) L[i][i] -= trace;
    Vec<3> m{next(), next(), next()};
    const double length = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    for (auto& value : m) value /= length;
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) sum += (L[i][j] + L[j][i]) * (L[i][j] + L[j][i]);
    EXPECT_LE(plane_shear_rate<3>(L, m), std::sqrt(0.5 * sum) * (1.0 + 1e-12));
  }
}

TEST(BasalPlane, BasalStrengthOnTheSurfaceShearBodyStrengthOtherwise) {  // basal_layer = "plane"
  auto rock = frictional(1.0e6, 34.0, 11.0, 1e3);
  rock.basal_cohesion = 0.0;
  rock.basal_plane = true;
  const double p = 3.0e6, rate = 0.5;
  const double basal = yield_stress(rock, p, true), body = yield_stress(rock, p, false);
  auto stress = [&](double resolved) {
    ViscosityContext context{rate, p, true};
    context.basal_shear_rate = resolved;
    return apparent_viscosity(rock, context) * rate;
  };
  const double viscous = rock.viscosity * rate;
  // Sliding over the surface: the basal strength, as without the plane.
  EXPECT_NEAR(stress(rate), basal + viscous, 1e-6 * basal);
  EXPECT_NEAR(apparent_viscosity(rock, {rate, p, true}) * rate, basal + viscous, 1e-6 * basal);
  // Half the rate on the plane: the plane yields at twice the element's stress, 2 tau_b, still
  // below the body's strength.
  ASSERT_LT(2.0 * basal, body);
  EXPECT_NEAR(stress(0.5 * rate), 2.0 * basal + viscous, 1e-6 * basal);
  // Little or no shear on the plane: the body yields first.
  EXPECT_NEAR(stress(0.05 * rate), body + viscous, 1e-6 * body);
  EXPECT_NEAR(stress(0.0), body + viscous, 1e-6 * body);
  // Off the basal boundary the resolved rate changes nothing.
  ViscosityContext interior{rate, p, false};
  interior.basal_shear_rate = rate;
  EXPECT_NEAR(apparent_viscosity(rock, interior) * rate, body + viscous, 1e-6 * body);
  // Without basal_plane (the default, the paper's rule) the whole element is weak.
  rock.basal_plane = false;
  EXPECT_NEAR(stress(0.0), basal + viscous, 1e-6 * basal);
}

// The frictional yield pressure of an element (MaterialTable::yield_pressure_weight): a
// free-surface element of a layer on a slope, two nodes at p = 0 and one at depth h, carries
// the shear of about h/2 of overburden; the mean of its nodes (h/3) gives it 1.5 times too
// little strength, the default blend 2h/3. A uniform pressure is returned as it is.
TEST(YieldPressure, FreeSurfaceElementGetsTwoThirdsOfItsDeepestNode) {
  MaterialTable table;
  EXPECT_DOUBLE_EQ(table.yield_pressure_weight, 0.5);
  const std::array<double, 3> surface{0.0, 0.0, 900.0};
  EXPECT_NEAR(yield_pressure(table, surface), 600.0, 1e-9);
  const std::array<double, 4> uniform{250.0, 250.0, 250.0, 250.0};
  EXPECT_NEAR(yield_pressure(table, uniform), 250.0, 1e-9);
  table.yield_pressure_weight = 0.0;  // the plain element mean
  EXPECT_NEAR(yield_pressure(table, surface), 300.0, 1e-9);
  // In tension the blend stays what it is; Eq. 10 then clamps it at 0 (NoFrictionalStrengthInTension).
  table.yield_pressure_weight = 0.5;
  const std::array<double, 3> tension{-300.0, -300.0, -600.0};
  EXPECT_NEAR(yield_pressure(table, tension), -0.5 * 400.0 - 0.5 * 300.0, 1e-9);
}

TEST(BasalGroups, DefaultIsTheBasalGroupAndCanBeWidened) {
  MaterialTable table;
  EXPECT_TRUE(is_basal_group(table, BoundaryGroup::basal));
  EXPECT_FALSE(is_basal_group(table, BoundaryGroup::terrain));
  EXPECT_FALSE(is_basal_group(table, BoundaryGroup::wall));
  table.basal_groups = {BoundaryGroup::basal, BoundaryGroup::terrain, BoundaryGroup::wall};
  EXPECT_TRUE(is_basal_group(table, BoundaryGroup::terrain));
  EXPECT_FALSE(is_basal_group(table, BoundaryGroup::none));
}

TEST(Stabilization, CapForEveryMaterialOnlyAboveIt) {
  MaterialTable table;
  table.max_stabilization_viscosity = 0.1;
  const auto sand = bingham(200.0, 1.0e-3, 1000.0);
  const double at_rest = apparent_viscosity(sand, {0.0, 0.0, false});
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, sand, at_rest), 0.1);
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, sand, 0.05), 0.05);
  Material water;
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, water, 1.0e-3), 1.0e-3);
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, 1.0e-3), 1.0e-3);
}

TEST(Picard, RelaxedUpdateIsTheWeightedGeometricMean) {
  MaterialTable table;
  table.viscosity_relaxation = 0.5;
  EXPECT_NEAR(relaxed_viscosity(table, 1e6, 1e-2), 1e2, 1e-9);
  EXPECT_DOUBLE_EQ(relaxed_viscosity(table, 0.0, 3.0), 3.0);   // no previous iterate
  EXPECT_DOUBLE_EQ(relaxed_viscosity(table, 3.0, 0.0), 0.0);   // inviscid now (p = 0)
  table.viscosity_relaxation = 1.0;
  EXPECT_DOUBLE_EQ(relaxed_viscosity(table, 1e6, 1e-2), 1e-2);  // plain Picard
}

// One element of a layer in simple shear, inertia A (= rho h^2 / dt) against the law:
// A g + tau(g) = S. Picard freezes mu_bar(g_k) and solves (A + mu_bar) g_{k+1} = S. For a
// law whose stress grows and whose mu_bar falls with the rate (Eq. 9, 11) the map contracts
// with factor (tau - g tau') / S < 1 at the solution: it converges, slowly when the stress
// is near yield and inertia is small. This is the iteration of the scheme, reduced to 1D.
TEST(Picard, ConvergesOnTheOneElementShearProblem) {
  const auto sand = bingham(200.0, 1.0e-3, 1000.0);
  for (double A : {1.0, 100.0, 1e4})
    for (double S : {50.0, 250.0, 2000.0}) {
      double rate = 0.0;
      int iterations = 0;
      for (; iterations < 20000; ++iterations) {
        const double next = S / (A + apparent_viscosity(sand, {rate, 0.0, false}));
        const bool done = std::abs(next - rate) <= 1e-12 * std::abs(next);
        rate = next;
        if (done) break;
      }
      EXPECT_LT(iterations, 20000) << "A " << A << " S " << S;
      EXPECT_NEAR(A * rate + shear_stress(sand, rate), S, 1e-8 * S) << "A " << A << " S " << S;
    }
}

TEST(CaseConversion, DegreesBecomeRadiansAndNamesKeepTheirOrder) {
  formats::CaseConfig config;
  formats::MaterialSection water;
  water.name = "water";
  formats::MaterialSection slide;
  slide.name = "slide";
  slide.model = formats::MaterialModel::frictional_viscoplastic;
  slide.density = 1620.0;
  slide.viscosity = 0.0;
  slide.friction_angle = 43.0;
  slide.basal_friction_angle = 24.0;
  slide.basal_cohesion = 0.0;
  slide.regularization = 500.0;
  config.materials["water"] = water;
  config.materials["slide"] = slide;
  const auto table = material_table_from_case(config);
  ASSERT_EQ(table.materials.size(), 2u);
  EXPECT_EQ(material_index(table, "slide"), 0);  // sorted names
  EXPECT_EQ(material_index(table, "water"), 1);
  EXPECT_EQ(material_index(table, "rock"), -1);
  const auto& s = table.materials[0];
  EXPECT_EQ(s.model, MaterialModel::frictional_viscoplastic);
  EXPECT_NEAR(s.friction_angle, 43.0 * deg, 1e-15);
  EXPECT_NEAR(s.basal_friction_angle, 24.0 * deg, 1e-15);
  EXPECT_EQ(s.basal_cohesion, 0.0);
  EXPECT_LT(table.materials[1].basal_cohesion, 0.0);  // not given: the body's cohesion
  EXPECT_DOUBLE_EQ(s.regularization, 500.0);
  EXPECT_LT(table.materials[1].basal_friction_angle, 0.0);  // none given: the bulk angle
}

}  // namespace
}  // namespace slidewave::solver
