// Constitutive laws of the reference paper (Sec. 2.2), as a table of plain structs.
//
// Every law of the paper is a "generalized Newtonian" fluid: the deviatoric stress is
// tau_ij = mu_bar * gamma_dot_ij (Eq. 4) with an apparent viscosity mu_bar that depends on
// the equivalent strain rate |gamma_dot| (Eq. 8) and, for the frictional law, on the
// pressure (Eq. 10). The two-step scheme therefore needs one number per element and
// iteration, mu_bar, and never knows which law produced it: adding a law means adding an
// enum value and a branch in apparent_viscosity(), not touching the scheme.
//
//   newtonian                 mu_bar = mu                                          (Eq. 6)
//   bingham                   mu_bar = mu + tau_0 (1 - exp(-m |g|)) / |g|          (Eq. 9)
//   frictional_viscoplastic   the same with tau_0 = c + max(p, 0) tan(phi)         (Eq. 10-11)
//
// with |g| = sqrt(1/2 gamma_ij gamma_ij), gamma_ij = dv_i/dx_j + dv_j/dx_i, so that in
// simple shear |g| = |du/dy| and the shear stress is mu du/dy + tau_0 (1 - exp(-m |du/dy|)):
// Bingham's tau_0 + mu |g| once m |g| >> 1, a very viscous fluid (mu_bar -> mu + m tau_0)
// below |g| ~ 1/m. p is the pressure, compression positive; a material in tension (p < 0)
// keeps its cohesion but has no frictional strength.
//
// How the scheme copes with mu_bar ~ m tau_0 at rest (huge: 2e5 Pa s for the Rzadkiewicz sand,
// ~1e6 Pa s for a granular slide at rest), see also solver/time/two_step_scheme.cpp:
//   - Picard on mu_bar: each nonlinear iteration evaluates mu_bar with the strain rate of the
//     current velocity iterate and the pressure of the previous pressure solve, then solves
//     the momentum equation, linear in the velocity increment. For one element in simple
//     shear the Picard map contracts with factor (tau - g dtau/dg) / (applied stress) < 1
//     (tests/unit/materials): it converges, but slowly near yield when inertia is small;
//   - options of the table: log-space under-relaxation of the update (viscosity_relaxation)
//     and a number of iterations after which mu_bar is frozen for the rest of the step
//     (viscosity_update_iterations; 1 lags mu_bar by one time step);
//   - a cap of the viscosity inside the FIC stabilization terms only (stabilization_viscosity):
//     with the full mu_bar, tau ~ h^2 / (8 mu_bar) would vanish and leave the equal-order
//     pressure without stabilization exactly where the material is at rest; and the
//     free-surface term's pressure 2 mu_bar d_n, taken from the velocity iterate, feeds back
//     into the velocity with a gain ~ 2 mu / (mu + rho h^2 / dt): above 1 for a stiff
//     material, and the pressure then grows tenfold per iteration (measured). The
//     momentum matrix keeps the full mu_bar;
//   - the momentum matrix spans many decades of viscosity: cases with yield-stress
//     materials use the direct solver (CHOLMOD) for momentum, not CG, and tolerances of
//     1e-3 (the Picard iteration gains little below; tests/unit/materials and the cases).
//   Measured (tests/unit/materials/test_yield_layers.cpp): a Bingham layer below yield stays
//   at 1.5e-5 of its Newtonian speed with 1-2 iterations per step at dt = 5 ms; flowing
//   layers and sliding blocks need 10-25 Picard iterations per step.
//
// Mixed elements (nodes of different materials, e.g. at the water-slide interface) take
// the material held by most of their non-rigid nodes; a tie goes to the lower material
// index, i.e. the first in the material table (the same rule as solver/remesh). Rigid
// nodes do not vote. The element's density, viscosity and bulk modulus are then all those
// of that one material, so mass is counted once, with one density per element.
//
// Basal friction (paper Sec. 3.2 and 4.2): an element with a node on a rigid boundary whose
// group is in MaterialTable::basal_groups uses the material's basal_friction_angle instead of
// friction_angle in Eq. 10. The layer of elements along the failure surface is where the
// slide shears, so its yield stress is the one of the sliding contact (24 deg under the
// Fritz gravel, 11 deg under Vajont), while the slide body keeps its internal angle. The
// contact's cohesion is basal_cohesion (default: the body's): a failure surface of residual
// strength is frictional only (Vajont's clay shear band, c = 0 under a rock mass of
// c = 1000 kPa; with the body's cohesion on the basal layer the slide stands at a factor of
// safety ~1 and never starts: measured on the demo, rock speed 0.2 m/s over 10 s). Its
// pressure is the element's mean (basal_yield_pressure: what makes the friction that of the
// moving mass, the wall nodes keeping a share of the layer's weight).
//
// With Material::basal_plane (case file: basal_layer = "plane") the basal strength is that of
// a plane in the element, the failure surface, not of the whole element: mu_bar is the
// smaller of the body's (tau_body (1 - exp(-m |g|)) / |g|) and the plane's
// (tau_basal (1 - exp(-m |g_n|)) / |g_n|), |g_n| the shear rate resolved on the plane
// (plane_shear_rate, the normal the mean of the element's basal nodes' normals), so that the
// element's stress mu_bar gamma satisfies both criteria: the body's on |tau|, the contact's on
// the shear stress it puts on the surface. Sliding over the surface (simple shear parallel
// to it, |g_n| = |g|) is resisted by the basal strength as with the whole element weak; the
// element's other modes (a flank sheared against its neighbour, stretching along the slope,
// compaction onto the surface) by the body's. Why: every element with a node on the surface
// shears (its rigid nodes hold still), so the basal strength must be on all of them, not only
// on those with a whole face there (with that rule the Vajont demo stands still: rock 90th
// percentile 0.13 m/s over 12 s, session 8 as in session 5); but an element is as thick as the
// mesh is coarse, and at 60 m the elements on the Vajont failure surface hold 54 % of the
// slide's nodes: with the whole element weak, half of a c = 1000 kPa rock mass is a c = 0,
// 11 deg material in every mode. Not the default: it never gives less strength than the whole
// weak element, and the sliding block (cases/sliding-block, h = 1 cm, remeshing every step),
// already 7.3 % under its closed-form acceleration, goes to 11.5 % under (the test's 10 %);
// a cohesionless slide on a fine mesh has no body strength for the plane to protect.
#pragma once

#include "solver/mesh/particle_mesh.hpp"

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
  double basal_cohesion = -1.0;        // Pa; < 0: same as cohesion
  // Where the basal strength acts (header, "The basal strength ..."): false, the paper's, on
  // the whole element; true, on the shear resolved on the failure surface's plane.
  bool basal_plane = false;
  double regularization = 1000.0; // s (Papanastasiou m of Eq. 9)
  // Index of the pore fluid of a submerged permeable slide (frictional only; -1: none, the
  // paper's total pressure): Eq. 10 then takes the effective pressure p - p_w, p_w the pore
  // fluid's hydrostatic pressure (solver/materials/pore_pressure.hpp).
  int pore_fluid = -1;
};

struct MaterialTable {
  std::vector<Material> materials;
  // Upper bound of the viscosity used inside the FIC stabilization parameter tau:
  // a yield-stress material at rest has mu_bar ~ m * tau_0 (huge), which would make
  // tau ~ h^2 / (8 mu_bar) vanish and leave the equal-order pressure unstabilized.
  // The momentum equation keeps the full mu_bar; only tau and the free-surface pressure
  // 2 mu d_n of the FIC boundary term use min(mu_bar, this), for every material.
  double max_stabilization_viscosity = 0.1;  // Pa s
  // Weight of the new Picard value of mu_bar, in log space (relaxed_viscosity): 1 is plain
  // Picard, 0.5 the geometric mean of the new and previous iterates.
  double viscosity_relaxation = 1.0;
  // Nonlinear iterations of a step in which mu_bar is re-evaluated (Picard); after them it
  // stays frozen so that the velocity-pressure iteration converges on a fixed linear
  // operator. 1: mu_bar lagged by one step (from v^n, p^n); large: full Picard.
  int viscosity_update_iterations = 1000;
  // The pressure of the frictional yield stress (Eq. 10) of an element, from its P1 nodal
  // pressures: (1 - w) p_mean + w p_max. The element's shear stress is constant and must
  // carry the weight above the element's lower face, while the mean of its nodal pressures
  // is the pressure at its centroid: an element with two nodes on a free surface (p ~ 0)
  // carries about rho g (h/2) sin(theta) on a slope with only rho g (h/3) cos(theta) of
  // pressure, 1.5 times too little strength, and a cohesionless surface layer flows at any
  // slope above phi / 1.5 (measured: the top of a 40 deg block on a 35 deg bed flowed at
  // ~1 m/s). w = 0.5 gives it 2 h/3 of pressure: it holds where the continuum holds. In the
  // interior (pressure nearly uniform over an element) the choice changes little.
  // Elements on a basal boundary take the plain mean instead (basal_yield_pressure below).
  double yield_pressure_weight = 0.5;
  // Rigid boundary groups whose elements use basal_friction_angle. DESIGN's `basal` by
  // default; add terrain, dam, ... to give every rigid contact the basal angle.
  std::vector<BoundaryGroup> basal_groups{BoundaryGroup::basal};
};

// Where an element sits: elements touching a rigid boundary of a basal group use the
// basal friction angle (paper Sec. 3.2 and 4.2) on the shear resolved on that boundary.
struct ViscosityContext {
  double equivalent_strain_rate = 0.0;  // |gamma_dot| = sqrt(1/2 gamma_dot_ij gamma_dot_ij), 1/s
  double pressure = 0.0;                // Pa, compression positive
  bool on_basal_boundary = false;
  // On a basal boundary: the shear rate resolved on the failure surface's plane
  // (plane_shear_rate). Negative: not given, the element takes the basal strength whatever
  // its deformation.
  double basal_shear_rate = -1.0;
};

// tau_0 of Eq. 9 (bingham) or Eq. 10 (frictional: c + max(p, 0) tan(phi), c and phi those of
// the contact on a basal boundary); 0 for a Newtonian fluid.
double yield_stress(const Material& material, double pressure, bool on_basal_boundary);

// Apparent viscosity mu_bar (Pa s) of Eq. 6 (newtonian), Eq. 9 (Papanastasiou-regularized
// Bingham) and Eq. 11 (frictional viscoplastic: tau_0 = c + p tan(phi), with no
// frictional strength in tension: p < 0 counts as 0). A frictional element on a basal
// boundary with context.basal_shear_rate given: the weaker of body and plane (header).
double apparent_viscosity(const Material& material, const ViscosityContext& context);

// The viscosity used in the stabilization parameter tau (see max_stabilization_viscosity).
double stabilization_viscosity(const MaterialTable& table, const Material& material, double apparent);
double stabilization_viscosity(const MaterialTable& table, double apparent);

// The pressure of Eq. 10 for one element from its nodal pressures (see yield_pressure_weight).
template <std::size_t N>
double yield_pressure(const MaterialTable& table, const std::array<double, N>& nodal_pressures);

// The same for an element on a basal boundary: the mean of its nodal pressures, the pressure
// at its centroid, rather than the contact pressure of its wall nodes. The wall nodes are
// no-slip and keep the lumped share of the basal layer's mass (V_e / (Dim + 1) per wall node),
// whose weight goes into the wall: the moving nodes above are driven by the weight of
// their own mass only. A layer of thickness d over a bed of length L holds elements with
// k = 1..Dim wall nodes; one with k wall nodes loses k/(Dim+1) of its mass to the wall, and
// its mean pressure is below the contact pressure by rho g_n d (Dim+1-k)/(Dim+1); summed
// over the layer (in 2D, as many elements with one wall node as with two) both come to
// rho g_n d L / 2: the friction tan(phi_b) p_mean A_e / d of the elements is then exactly
// tan(phi_b) times the normal weight of the moving mass, and a rigid block slides at
// g (sin(theta) - cos(theta) tan(phi_b)). With the contact pressure (or any weight towards
// the highest nodal pressure) the friction is that of the whole mass while the driving
// weight lacks the wall nodes' share (measured on cases/sliding-block, h = 1 cm: 4% of the
// mass at the start, 13% at 1 s as the block spreads, and 2.2 m/s2 instead of 2.70).
template <std::size_t N>
double basal_yield_pressure(const std::array<double, N>& nodal_pressures);

// |gamma n - (n . gamma n) n|, gamma = L + L^T, n a unit normal: the engineering shear rate
// on the plane of normal n (in simple shear parallel to the plane, |du/dy| = the element's
// equivalent_strain_rate; never more than it for an isochoric flow).
template <int Dim>
double plane_shear_rate(const std::array<std::array<double, Dim>, Dim>& L, const Vec<Dim>& n);

// Under-relaxed Picard update of mu_bar: exp((1-w) ln previous + w ln candidate), w the
// table's viscosity_relaxation. Returns the candidate when there is no positive previous
// value (first iteration) or either value is zero (an inviscid frictional element at p = 0).
double relaxed_viscosity(const MaterialTable& table, double previous, double candidate);

// Whether a rigid node of this group makes its elements use the basal friction angle.
bool is_basal_group(const MaterialTable& table, BoundaryGroup group);

// The mixed-element rule (header comment): the material of most non-rigid nodes, ties to
// the lower index (deterministic). Returns -1 if all nodes are rigid.
template <std::size_t N>
int element_material(const MaterialTable& table, const std::array<int, N>& node_materials);

}  // namespace slidewave::solver

#include "solver/materials/material_inl.hpp"
