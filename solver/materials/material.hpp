// Constitutive laws of the reference paper (Sec. 2.2), as a table of plain structs.
//
// Every law of the paper is a "generalized Newtonian" fluid: the deviatoric stress is
// tau_ij = mu_bar * gamma_dot_ij (Eq. 4) with an apparent viscosity mu_bar that depends on
// the equivalent strain rate |gamma_dot| (Eq. 8) and, for the frictional law, on the
// pressure (Eq. 10). The two-step scheme therefore needs one number per element and
// iteration, mu_bar, and never knows which law produced it: adding a law means adding an
// enum value and a branch in apparent_viscosity(), not touching the scheme.
//
// Mixed elements (nodes of different materials, e.g. at the water-slide interface) take
// the material held by most of their non-rigid nodes; a tie goes to the lower material
// index, i.e. the first in the material table (the same rule as solver/remesh). Rigid
// nodes do not vote. The element's density, viscosity and bulk modulus are then all those
// of that one material, so mass is counted once, with one density per element.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace slidewave::solver {

enum class MaterialModel : std::uint8_t { newtonian, bingham, frictional_viscoplastic };

struct Material {
  std::string name;
  MaterialModel model = MaterialModel::newtonian;
  double density = 1000.0;        // kg/m3
  double viscosity = 1.0e-3;      // Pa s (the plastic viscosity mu of Eq. 9-11)
  double bulk_modulus = 2.1e9;    // Pa (kappa of Eq. 2)
  double yield_stress = 0.0;      // Pa (tau_0 of Eq. 9, bingham)
  double cohesion = 0.0;          // Pa (c of Eq. 10)
  double friction_angle = 0.0;    // rad (phi of Eq. 10)
  double basal_friction_angle = -1.0;  // rad; < 0: same as friction_angle
  double regularization = 1000.0; // s (Papanastasiou m of Eq. 9)
};

struct MaterialTable {
  std::vector<Material> materials;
  // Upper bound of the viscosity used inside the FIC stabilization parameter tau:
  // a yield-stress material at rest has mu_bar ~ m * tau_0 (huge), which would make
  // tau ~ h^2 / (8 mu_bar) vanish and leave the equal-order pressure unstabilized.
  // The momentum equation keeps the full mu_bar; only tau uses min(mu_bar, this).
  double max_stabilization_viscosity = 0.1;  // Pa s
};

// Where an element sits: elements touching a rigid boundary of group `basal` use the
// basal friction angle (paper Sec. 3.2 and 4.2).
struct ViscosityContext {
  double equivalent_strain_rate = 0.0;  // |gamma_dot| = sqrt(1/2 gamma_dot_ij gamma_dot_ij), 1/s
  double pressure = 0.0;                // Pa, compression positive
  bool on_basal_boundary = false;
};

// Apparent viscosity mu_bar (Pa s) of Eq. 6 (newtonian), Eq. 9 (Papanastasiou-regularized
// Bingham) and Eq. 11 (frictional viscoplastic: tau_0 = c + p tan(phi), with no
// frictional strength in tension: p < 0 counts as 0).
double apparent_viscosity(const Material& material, const ViscosityContext& context);

// The viscosity used in the stabilization parameter tau (see max_stabilization_viscosity).
double stabilization_viscosity(const MaterialTable& table, double apparent);

// The mixed-element rule (header comment): the material of most non-rigid nodes, ties to
// the lower index (deterministic). Returns -1 if all nodes are rigid.
template <std::size_t N>
int element_material(const MaterialTable& table, const std::array<int, N>& node_materials);

}  // namespace slidewave::solver

#include "solver/materials/material_inl.hpp"
