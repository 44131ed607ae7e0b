#include "solver/materials/material.hpp"

#include <algorithm>
#include <cmath>

namespace slidewave::solver {
namespace {

// Papanastasiou's factor (1 - exp(-m g)) / g of Eq. 9, with its finite limit m at rest
// (a series expansion below 1e-8 avoids 0/0 and cancellation).
double regularized_inverse_rate(double m, double rate) {
  const double x = m * rate;
  if (x < 1.0e-8) return m * (1.0 - 0.5 * x);
  return -std::expm1(-x) / rate;
}

}  // namespace

double yield_stress(const Material& material, double pressure, bool on_basal_boundary) {
  switch (material.model) {
    case MaterialModel::newtonian:
      return 0.0;
    case MaterialModel::bingham:
      return material.yield_stress;
    case MaterialModel::frictional_viscoplastic: {
      const double phi = on_basal_boundary && material.basal_friction_angle >= 0.0 ? material.basal_friction_angle
                                                                                   : material.friction_angle;
      const double c = on_basal_boundary && material.basal_cohesion >= 0.0 ? material.basal_cohesion : material.cohesion;
      // Mohr-Coulomb in the mono-phase model: p is the total pressure of the slide
      // (paper Sec. 2.2, no effective stress), or with Material::pore_fluid the effective
      // pressure the scheme passes (materials/pore_pressure.hpp). In tension there is no
      // friction to mobilize.
      const double compression = std::max(pressure, 0.0);
      return c + compression * std::tan(phi);
    }
  }
  return 0.0;
}

double apparent_viscosity(const Material& material, const ViscosityContext& context) {
  if (material.model == MaterialModel::newtonian) return material.viscosity;
  const double m = material.regularization;
  const double tau0 = yield_stress(material, context.pressure, context.on_basal_boundary);
  const double rate = context.equivalent_strain_rate;
  if (!material.basal_plane || !context.on_basal_boundary || context.basal_shear_rate < 0.0 ||
      material.model != MaterialModel::frictional_viscoplastic)
    return material.viscosity + tau0 * regularized_inverse_rate(m, rate);
  // A weak plane in a strong body: the element's stress mu_bar gamma must stay within the
  // body's criterion (|tau| <= tau_body) and, resolved on the failure surface, within the
  // plane's (mu_bar |g_n| <= tau_basal); the weaker of the two sets mu_bar.
  const double body = yield_stress(material, context.pressure, false) * regularized_inverse_rate(m, rate);
  const double plane = tau0 * regularized_inverse_rate(m, context.basal_shear_rate);
  return material.viscosity + std::min(body, plane);
}

double stabilization_viscosity(const MaterialTable& table, const Material& /*material*/, double apparent) {
  // The same cap for every material, Newtonian included: a tau set by a large viscosity
  // (or a free-surface pressure 2 mu d_n with it) makes the staggered velocity-pressure
  // iteration of the scheme diverge once mu > ~ rho h^2 / dt; measured on a 50 Pa s
  // Newtonian layer (tests/unit/materials). More pressure diffusion is the price.
  return std::min(apparent, table.max_stabilization_viscosity);
}

double stabilization_viscosity(const MaterialTable& table, double apparent) {
  return std::min(apparent, table.max_stabilization_viscosity);
}

double relaxed_viscosity(const MaterialTable& table, double previous, double candidate) {
  const double w = table.viscosity_relaxation;
  if (!(previous > 0.0) || !(candidate > 0.0) || w >= 1.0) return candidate;
  return std::exp((1.0 - w) * std::log(previous) + w * std::log(candidate));
}

bool is_basal_group(const MaterialTable& table, BoundaryGroup group) {
  return std::find(table.basal_groups.begin(), table.basal_groups.end(), group) != table.basal_groups.end();
}

}  // namespace slidewave::solver
