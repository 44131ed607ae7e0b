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

double apparent_viscosity(const Material& material, const ViscosityContext& context) {
  switch (material.model) {
    case MaterialModel::newtonian:
      return material.viscosity;
    case MaterialModel::bingham:
      return material.viscosity +
             material.yield_stress *
                 regularized_inverse_rate(material.regularization, context.equivalent_strain_rate);
    case MaterialModel::frictional_viscoplastic: {
      const double phi = context.on_basal_boundary && material.basal_friction_angle >= 0.0
                             ? material.basal_friction_angle
                             : material.friction_angle;
      const double compression = std::max(context.pressure, 0.0);
      const double yield = material.cohesion + compression * std::tan(phi);
      return material.viscosity +
             yield * regularized_inverse_rate(material.regularization, context.equivalent_strain_rate);
    }
  }
  return material.viscosity;
}

double stabilization_viscosity(const MaterialTable& table, double apparent) {
  return std::min(apparent, table.max_stabilization_viscosity);
}

}  // namespace slidewave::solver
