// The apparent viscosities of the paper's Eq. 6, 9 and 11 and the mixed-element rule.
#include "solver/materials/material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace slidewave::solver {
namespace {

Material bingham(double tau0, double mu, double m) {
  Material material;
  material.model = MaterialModel::bingham;
  material.yield_stress = tau0;
  material.viscosity = mu;
  material.regularization = m;
  return material;
}

TEST(ApparentViscosity, NewtonianIsTheViscosity) {
  Material water;
  water.viscosity = 1.0e-3;
  EXPECT_DOUBLE_EQ(apparent_viscosity(water, {5.0, 1.0e4, false}), 1.0e-3);
}

TEST(ApparentViscosity, BinghamTendsToPlasticLawAtHighRate) {
  // For m |gamma| >> 1 Eq. 9 is tau = tau0 + mu |gamma|: mu_bar = mu + tau0 / |gamma|.
  const auto material = bingham(200.0, 1.0e-3, 1000.0);
  const double rate = 10.0;
  EXPECT_NEAR(apparent_viscosity(material, {rate, 0.0, false}), 1.0e-3 + 200.0 / rate, 1e-12);
}

TEST(ApparentViscosity, BinghamIsFiniteAtRest) {
  // The regularization's limit at rest: mu + m tau0 (no division by zero).
  const auto material = bingham(200.0, 1.0e-3, 1000.0);
  EXPECT_NEAR(apparent_viscosity(material, {0.0, 0.0, false}), 1.0e-3 + 1000.0 * 200.0, 1e-6);
  EXPECT_NEAR(apparent_viscosity(material, {1e-12, 0.0, false}), 1.0e-3 + 1000.0 * 200.0, 1e-3);
  // The shear stress mu_bar |gamma| grows with the rate (no softening branch).
  double previous = 0.0;
  for (double rate : {1e-6, 1e-4, 1e-3, 1e-2, 1.0, 100.0}) {
    const double stress = apparent_viscosity(material, {rate, 0.0, false}) * rate;
    EXPECT_GT(stress, previous);
    previous = stress;
  }
}

TEST(ApparentViscosity, FrictionalYieldGrowsWithPressureNotTension) {
  Material slide;
  slide.model = MaterialModel::frictional_viscoplastic;
  slide.viscosity = 0.0;
  slide.cohesion = 100.0;
  slide.friction_angle = 40.0 * std::numbers::pi / 180.0;
  slide.basal_friction_angle = 20.0 * std::numbers::pi / 180.0;
  slide.regularization = 1.0e4;
  const double rate = 1.0;  // m |gamma| >> 1: mu_bar |gamma| is the yield stress
  const double p = 1.0e4;
  EXPECT_NEAR(apparent_viscosity(slide, {rate, p, false}) * rate, 100.0 + p * std::tan(slide.friction_angle), 1e-6);
  EXPECT_NEAR(apparent_viscosity(slide, {rate, p, true}) * rate, 100.0 + p * std::tan(slide.basal_friction_angle), 1e-6);
  EXPECT_NEAR(apparent_viscosity(slide, {rate, -p, false}) * rate, 100.0, 1e-6);
}

TEST(StabilizationViscosity, CappedForYieldMaterialsAtRest) {
  MaterialTable table;
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, 1.0e-3), 1.0e-3);
  EXPECT_DOUBLE_EQ(stabilization_viscosity(table, 2.0e5), table.max_stabilization_viscosity);
}

TEST(ElementMaterial, MajorityOfFluidNodesThenLowestIndex) {
  MaterialTable table;
  table.materials.resize(2);
  EXPECT_EQ(element_material(table, std::array<int, 3>{1, 1, 0}), 1);
  EXPECT_EQ(element_material(table, std::array<int, 3>{1, 0, -1}), 0);  // tie: lower index
  EXPECT_EQ(element_material(table, std::array<int, 4>{-1, 1, -1, -1}), 1);  // rigid nodes do not vote
  EXPECT_EQ(element_material(table, std::array<int, 3>{-1, -1, -1}), -1);
}

}  // namespace
}  // namespace slidewave::solver
