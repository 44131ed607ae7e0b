// One time step of the FIC-stabilized two-step velocity-pressure implicit scheme
// (reference paper Sec. 2.3.1): at each nonlinear iteration k
//   1. K dv = R(v^k, p^k)            momentum, for velocity increments
//   2. v^{k+1} = v^k + dv
//   3. x^{k+1} = x^n + dt ((1-theta) v^n + theta v^{k+1})      updated Lagrangian
//   4. H p^{k+1} = F_p(v^{k+1}, p^k)  continuity, for the pressure
//   5. stresses from v^{k+1}, p^{k+1} (evaluated inside the next assembly)
//   6. stop when |dv|/|v| <= e_v and |p^{k+1}-p^k|/|p| <= e_p.
// Element terms: fem/fluid_element.hpp. Time integration of the velocity:
//   a^{n+1} = (v^{n+1} - v^n) / (theta dt) - (1 - theta)/theta a^n,
// theta = 1/2 is the trapezoidal rule whose inertia term is the paper's 2 rho / dt;
// theta = 1 (backward Euler, the default) damps the start-up transient of a fluid
// released from rest with zero pressure, which the trapezoidal rule keeps ringing.
//
// Boundary conditions: rigid no-slip nodes keep their velocity (prescribed); rigid
// free-slip nodes keep the normal component (nodes.normal) and slide freely along the
// wall. Both are imposed by projection, which keeps K symmetric positive definite:
//   K~ = P K_stiffness P + (m/(theta dt)) I,  R~ = P R,  P = 0 (no-slip) or I - n n^T (slip).
// A boundary face of free-slip nodes spanning two facing walls is a lid over the fluid, not
// a wall: it gets the free-surface condition, and its nodes are prescribed the tangential
// mean velocity of the fluid nodes of their elements (two_step_scheme.cpp).
// Rigid nodes do not move (walls are fixed in this version).
#pragma once

#include "solver/linalg/linear_solver.hpp"
#include "solver/materials/material.hpp"
#include "solver/mesh/particle_mesh.hpp"

#include <memory>
#include <vector>

namespace slidewave::solver {

template <int Dim>
struct SchemeSettings {
  Vec<Dim> gravity{};
  double theta = 1.0;
  double velocity_tolerance = 1.0e-4;   // e_v
  double pressure_tolerance = 1.0e-4;   // e_p
  int max_iterations = 10;
  // After max_iterations a step is still accepted when both errors are below this factor
  // times their tolerance (flagged loosely_converged); otherwise the driver cuts dt back.
  // With the mesh-scale bulk tangent few steps need it (2D dam break: 2 of 141 steps, at
  // 2x the tolerance; lab cases of materials/: none beyond 2x), but cutting dt back for a
  // step that is within a few times the tolerance costs many steps and changes little.
  double acceptance_factor = 100.0;
  // Bulk tangent kappa_t of K (A.2). It stands for the pressure's response to a change
  // of volume, and the staggered iteration converges only as well as it predicts it: for
  // a mode of wavenumber k the error factor per iteration is
  //   f(k) = 1 - (rho/dt + k^2 kappa_eff(k)) / (rho/dt + k^2 kappa_t),
  //   kappa_eff(k) = 1 / (1/(kappa dt) + tau k^2),  tau ~ dt/rho,
  // where kappa_eff is what the FIC continuity equation actually does: compressibility
  // (kappa dt) for long waves, a pressure Poisson equation (rho/(dt k^2)) for short ones.
  // For the usual PFEM steps (dt >> h/c) every resolved mode is in the Poisson regime,
  // k^2 kappa_eff = rho/dt for all k, and no single kappa_t fits all of them:
  // - the paper's kappa dt (s = k^2 kappa_t dt / rho >> 1) and a tangent sized on the
  //   longest wave of the body (s = 1 there, s ~ (L/h)^2 on the mesh scale) both leave the
  //   short modes at f = (s-1)/(s+1) -> 1: the element-wise div-div term locks them. The
  //   iteration then stalls (measured on the 2D dam break, 10 cells across: every step ran
  //   to max_iterations, e_p ~ 3e-3, Anderson reducing the error by ~0.8 per iteration);
  // - sized on the mesh scale (s <= 1 for every mode) nothing locks: the long modes have
  //   f -> -1, and the free-surface terms (the rho a_n of A.6, the Robin condition) give
  //   some modes a response above rho/dt, so the plain iteration diverges (measured: x1.4
  //   to x2.2 per iteration at dt = 1 ms) and Anderson acceleration (below) is what makes it
  //   converge, to the paper's 1e-4 in 7-10 iterations on the dam break.
  // (Measured with the paper's continuity, its inertia on the free surface only. With the
  // whole momentum residual in the FIC term, fem/fluid_element.hpp, the lagged pressure's
  // share of div v cancels in the inviscid limit: columns at rest take 1 iteration per step,
  // the dambreak-2d medium run 6.3 on average instead of 9.2.)
  // kappa_t = kappa_eff(k_h) per element, k_h = bulk_tangent_wavenumber / h_e.
  double bulk_tangent_wavenumber = 6.0;
  // Anderson acceleration of the velocity iterates: depth = number of previous iterates
  // mixed in (0: plain iteration, which diverges with the mesh-scale bulk tangent).
  int acceleration_depth = 4;
  // false: K is factorized once per step and reused by the later iterations (a modified
  // Newton step: same fixed point, the residual is always current). The numeric
  // factorization of K dominates a 3D step (bench/solver), so this trades iterations for
  // factorizations. Measured on the 3.5k-node 3D column, 1 thread, one run after the other:
  // 0.72 s of CPU per step against 1.99 (9.3 iterations against 10); but steps accepted
  // loosely after max_iterations are then further from converged: as the default it failed
  // rzadkiewicz-3d (sand at 17 m/s), fritz-2d and restart.cli.escape's volume balance.
  bool refactorize_momentum_every_iteration = true;
  // Flat slivers (solver/mesh/geometry.hpp, is_flat_sliver: four nearly co-planar nodes,
  // which the Delaunay mesh of a moved lattice has by the hundred) are left out of the
  // assembly but for their pressure-velocity coupling and their mass: what they hold is a
  // rounding of the volume, while their stiffness, deviatoric stress and tau-Laplacian go
  // like face area^2 / volume (K's Jacobi-CG: 760 iterations after a remesh of the 3D
  // lattice column instead of 19; bench/solver/README.md) and their pressure force
  // V p grad N_a, with |V|, flips when a step turns one over (a cut-back on nearly every
  // 3D step). What they keep is written with the signed volume, continuous through the flat
  // configuration: the pressure force and the volume rate through their face vectors (the
  // discrete gradient and divergence stay each other's transpose, and close the
  // neighbours' faces) and the lumped mass, so that hydrostatics stays exact
  // (two_step_scheme.cpp, sliver_pressure_force). A sliver whose node would be left in no
  // assembled element is kept whole. Measured when set_mesh is called (the remeshed step
  // start), for the whole step.
  bool exclude_slivers = true;
  // K's iterative solve to a relative residual that loosens as the nonlinear iteration
  // converges (two_step_scheme.cpp, momentum_tolerance; an inexact Newton's forcing term):
  // the increment is solved from zero every iteration, so a fixed relative residual asks the
  // same decades of CG on the last, tiny increments as on the first. Measured on the Vajont
  // medium (52.8k nodes, rock at up to ~1e9 Pa s, Jacobi-CG): see cases/vajont/README.md.
  // Direct solves (cholmod) are exact and unaffected.
  bool adaptive_momentum_tolerance = true;
  double max_adaptive_tolerance = 1.0e-2;
  // Fluid nodes whose path of the step reaches a wall face (ParticleMesh::walls) are stopped
  // there within the step's iteration, their velocity into the wall prescribed, so that the
  // continuity gives the volume the wall holds back to the rest of the fluid
  // (two_step_scheme.cpp, stop_at_walls). false: only the driver's contact pass after the step.
  bool stop_at_walls = true;
  linalg::SolverSettings momentum_solver{linalg::SolverKind::cholmod, 1.0e-10, 2000};
  linalg::SolverSettings pressure_solver{linalg::SolverKind::cholmod, 1.0e-10, 2000};
};

struct StepStatistics {
  int iterations = 0;
  double velocity_error = 0.0;
  double pressure_error = 0.0;
  bool converged = false;
  bool loosely_converged = false;      // accepted after max_iterations (acceptance_factor)
  bool finite = true;
  bool inverted_element = false;       // an element turned inside out during the iterations
  std::size_t wall_contacts = 0;       // fluid nodes stopped at a wall within the step (stop_at_walls)
  int momentum_solver_iterations = 0;  // summed over the nonlinear iterations
  int pressure_solver_iterations = 0;
  double assembly_seconds = 0.0;
  // Whole linear-solver time of each system (analyze + factorize + solve), and the parts
  // of it spent in the symbolic analysis (once per mesh) and the numeric factorization
  // or preconditioner setup (bench/solver splits the step with them).
  double momentum_solve_seconds = 0.0;
  double pressure_solve_seconds = 0.0;
  double momentum_analyze_seconds = 0.0;
  double pressure_analyze_seconds = 0.0;
  double momentum_factorize_seconds = 0.0;
  double pressure_factorize_seconds = 0.0;
};

template <int Dim>
class TwoStepScheme {
 public:
  TwoStepScheme(MaterialTable materials, SchemeSettings<Dim> settings);
  ~TwoStepScheme();

  // After every change of connectivity (remesh): numbering of the active nodes (those in
  // an element), element materials (mixed rule of materials/), matrix patterns, and the
  // symbolic analysis of the linear solvers. Not repeated within a step.
  void set_mesh(ParticleMesh<Dim>& mesh);
  // Frees what set_mesh built for the last mesh (element arrays, matrices, patterns, the
  // solvers' factors): before a remesh and at the start of set_mesh, so that the old arrays
  // are not alive next to the triangulation and the new arrays (peak memory, issue 3).
  // nodal_mass() and element_viscosity() stay (the step's report reads them).
  void release_mesh_storage();

  // Advances from the state saved at the step start (x_old, v_old, p_old, a, p_rate) to
  // t + dt. Leaves x, v, p of the end of the step and updates a and p_rate. Non-active
  // (isolated) fluid nodes fly ballistically under gravity.
  StepStatistics solve_step(ParticleMesh<Dim>& mesh, double dt);

  const MaterialTable& materials() const { return materials_; }
  const SchemeSettings<Dim>& settings() const { return settings_; }
  SchemeSettings<Dim>& settings() { return settings_; }
  // Lumped nodal mass (kg) of the last assembly (0 for non-active nodes).
  const std::vector<double>& nodal_mass() const { return nodal_mass_; }
  // Apparent viscosity per element of the last assembly.
  const std::vector<double>& element_viscosity() const { return element_viscosity_; }
  // Flat slivers left out of the assembly (but for their coupling and mass) on the current
  // mesh (SchemeSettings::exclude_slivers).
  std::size_t excluded_slivers() const { return excluded_slivers_; }

 private:
  struct Workspace;
  bool assemble_momentum(const ParticleMesh<Dim>& mesh, double dt);
  bool assemble_pressure(const ParticleMesh<Dim>& mesh, double dt);
  void update_positions(ParticleMesh<Dim>& mesh, double dt) const;
  void mark_excluded_slivers(const ParticleMesh<Dim>& mesh);
  void prescribe_slaved_velocities(ParticleMesh<Dim>& mesh) const;
  double momentum_tolerance(int iteration, double previous_increment, double previous_scale) const;
  std::size_t stop_at_walls(ParticleMesh<Dim>& mesh, double dt);
  void close_contact_faces(const ParticleMesh<Dim>& mesh);
  void release_contacts(const ParticleMesh<Dim>& mesh);
  linalg::Vector accelerate(const linalg::Vector& v, const linalg::Vector& f, int iteration);

  MaterialTable materials_;
  SchemeSettings<Dim> settings_;
  std::unique_ptr<Workspace> work_;
  std::vector<double> nodal_mass_;
  std::vector<double> element_viscosity_;
  std::size_t excluded_slivers_ = 0;
};

}  // namespace slidewave::solver
