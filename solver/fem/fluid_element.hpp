// Element kernels of the FIC-stabilized two-step velocity-pressure scheme
// (reference paper Sec. 2.3.1 and Appendix A; Onate et al. 2014; Franci et al. 2015),
// for P1-P1 simplices in 2D (plane strain) and 3D.
//
// Notation: V element volume, N_a shape functions, h element size, rho density,
// mu the apparent viscosity (materials/), kappa the bulk modulus, dt the time step.
//
// Momentum (A.1-A.2), for velocity increments dv at fixed pressure:
//   K_ab = M_ab rho/(theta dt) + V B_a^T c B_b       R_a = m_a (g - a_a) - V sigma grad N_a
// with sigma = 2 mu dev(eps_dot) - p I and the tangent c of A.2:
//   c = kappa_t m m^T + mu (2 I_sym - 2/3 m m^T)   (Voigt; 4mu/3, -2mu/3 and mu in 2D)
// The bulk term kappa_t ~ kappa dt is the "bulk tangent matrix" of Franci et al. 2015:
// it tells the velocity step how the pressure will react to a change of volume, which
// is what makes the staggered iteration converge. It only affects the convergence path,
// not the converged solution, so the scheme sizes it on the mesh scale instead of kappa dt,
// which locks the short modes (two_step_scheme.hpp, SchemeSettings::bulk_tangent_wavenumber).
// The mass is lumped (row sum, P1): added per node by the scheme, not here.
//
// Continuity (A.3-A.6), for the pressure:
//   H = M/dt + M_tau/dt^2 + M_tau_b + L_tau
//   F = M/dt p^n + M_tau/dt^2 (p^n + dp^n/dt dt) - Q^T v + f_tau
//   M = int N N / kappa (lumped), M_tau = int tau rho / kappa N N (lumped),
//   L_tau = int tau grad N . grad N, Q^T v = int N div v (lumped: the element's dV/dt / (Dim+1)),
//   f_tau = int tau grad N . rho (g - a_h)  +  the free-surface penalty (face kernel).
// This is the FIC mass balance div v + (1/kappa) Dp/Dt + tau div r_m = 0 with the whole
// momentum residual r_m = -(rho a + grad p - div s - rho g) in the interior term (div s of
// P1 velocities is zero in an element), a_h the P1 interpolation of the nodal accelerations
// of the current iterate (the momentum's theta-scheme ones). The exact flow has r_m = 0, so
// the stabilization vanishes for it: consistent, and for q = 1 (the sum of the rows) the
// interior term is zero element by element (sum_a grad N_a = 0), so that
//   d(volume)/dt = int div v = - oint tau (2/h_n)(p - p_s) - int (1/kappa) Dp/Dt - ...,
// a volume change only where the surface pressure misses p_s, no sink of order dt.
// The paper (after Onate et al. 2014) keeps only grad p - rho g in the interior and puts the
// inertia on the free surface (f_tau's tau rho a_n): the two differ by tau rho div(a), which
// the M_tau term models as -(tau rho/kappa) D^2p/Dt^2 but which for an (almost)
// incompressible flow is tr(L L), the source of the pressure's Poisson equation, not zero:
// summed over the rows that version's whole volume rate was -oint tau rho a_n, O(dt)
// wherever the surface accelerates (cases/dambreak-2d/README.md, "Where the volume goes":
// 11.1% of the water lost over the medium run, 36% on the Tujunga demo) and O(dv) where it
// stops within a step (a jet's impact: 3-4% whatever dt).
// Why it also converges better: the momentum step gives rho a_h = rho g - M^-1 G p^k (+ the
// viscous and bulk-tangent forces), so the interior term is tau (L p^{k+1} - L_proj p^k),
// L_proj = D M^-1 G, while div v^{k+1} carries + (dt/rho) L_proj p^k: with tau = dt/rho (the
// inviscid limit) the lagged pressure cancels and a linear inviscid step converges in one
// iteration, where the surface-only version has the iteration factor -L^-1 L_proj (-> -1
// for the long modes: two_step_scheme.hpp, bulk_tangent_wavenumber). Measured: the columns
// at rest of tests/unit/solver/test_hydrostatic converge in 1 iteration per step, the
// dambreak-2d medium run in 6.3 on average (9.2 before, most steps at max_iterations = 10). At convergence the
// interior term is tau (L - L_proj) p, the pressure-gradient projection stabilization of
// P1-P1 (Codina & Blasco): it acts on the pressure modes the nodal gradient does not see.
// The sign of the body-force term is the one for which hydrostatics (grad p = rho g, a = 0) is
// an exact discrete solution: int tau grad N . (grad p - rho g + rho a) = 0.
//
// The volume rate: Q^T v is taken as the element's volume change over the step,
// (V(x^{n+1}) - V(x^n)) / dt, not as V(x^{n+1}) div v on the end-of-step mesh (what A.5 writes
// for the updated Lagrangian mesh). With x^{n+1} = x^n + dt v an element's measure is
// V^n det(I + dt L): in 2D V^n (1 + dt tr L + dt^2 det L), while V^{n+1} tr L^{n+1} =
// V^n (tr L + 2 dt det L), so constraining the end-of-step divergence left a volume change of
// -dt^2 V det L per element and step, O(dt) over a run and of one sign where the flow strains
// (det L = -|strain|^2 + omega^2 < 0 for tr L = 0): measured on the dambreak-2d medium run,
// once the interior inertia had removed the surface sink, +5.1% by T = 12 (+1.0% by T = 3),
// the mirror image of the -10.1% the end-of-step constraint and the surface inertia gave
// together. The exact change is the discrete geometric conservation: what the rows constrain
// is what the mesh does.
//
// Stabilization parameter (A.7): tau = (8 mu / h^2 + 2 rho / delta)^-1 with delta = 2 dt.
#pragma once

#include "solver/fem/element_geometry.hpp"
#include "solver/linalg/sparse_pattern.hpp"

#include <array>
#include <cmath>

namespace slidewave::solver::fem {

template <int Dim>
using Tensor = std::array<std::array<double, Dim>, Dim>;

// Velocity gradient L_ij = dv_i/dx_j of a P1 element.
template <int Dim>
Tensor<Dim> velocity_gradient(const SimplexGeometry<Dim>& g, const std::array<Vec<Dim>, Dim + 1>& v) {
  Tensor<Dim> L{};
  for (int a = 0; a < Dim + 1; ++a)
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j < Dim; ++j) L[i][j] += v[a][i] * g.gradient[a][j];
  return L;
}

template <int Dim>
double divergence(const Tensor<Dim>& L) {
  double div = 0.0;
  for (int i = 0; i < Dim; ++i) div += L[i][i];
  return div;
}

// |gamma_dot| = sqrt(1/2 gamma_ij gamma_ij), gamma_ij = L_ij + L_ji (paper Eq. 5, 8).
template <int Dim>
double equivalent_strain_rate(const Tensor<Dim>& L) {
  double sum = 0.0;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) {
      const double gamma = L[i][j] + L[j][i];
      sum += gamma * gamma;
    }
  return std::sqrt(0.5 * sum);
}

// Deviatoric stress 2 mu (eps_dot - tr(eps_dot)/3 I): the 3D deviator, also in plane
// strain, consistent with the 4/3 and -2/3 of the tangent c.
template <int Dim>
Tensor<Dim> deviatoric_stress(const Tensor<Dim>& L, double mu) {
  Tensor<Dim> s{};
  const double third_trace = divergence<Dim>(L) / 3.0;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) s[i][j] = mu * (L[i][j] + L[j][i]) - (i == j ? 2.0 * mu * third_trace : 0.0);
  return s;
}

inline double stabilization_tau(double mu, double h, double rho, double dt) {
  return 1.0 / (8.0 * mu / (h * h) + rho / dt);
}

// The internal-force part of the momentum residual, r_a = -V sigma grad N_a.
template <int Dim>
void momentum_residual(const SimplexGeometry<Dim>& g, const Tensor<Dim>& L, double pressure, double mu, double* residual) {
  const Tensor<Dim> s = deviatoric_stress<Dim>(L, mu);
  for (int a = 0; a < Dim + 1; ++a)
    for (int i = 0; i < Dim; ++i) {
      double force = 0.0;
      for (int j = 0; j < Dim; ++j) force += (s[i][j] - (i == j ? pressure : 0.0)) * g.gradient[a][j];
      residual[a * Dim + i] = -g.volume * force;
    }
}

// Entry (a, i; b, j) of the momentum element's V B^T c B, for a Dim + i <= b Dim + j (an
// entry of its upper triangle): V (lambda_product + mu (grad N_a[j] grad N_b[i] + delta_ij
// grad_dot)), lambda = bulk_tangent - 2 mu / 3, with the caller's lambda_product = (lambda
// grad N_a[i]) grad N_b[j] and grad_dot = grad N_a . grad N_b (summed over d in order). The
// products are taken in this order by both callers, the stored element (momentum_element)
// and the assembly that computes K's entries as it gathers them (two_step_scheme.cpp,
// momentum_strip), so that both give the same bits.
template <int Dim>
double momentum_entry(const SimplexGeometry<Dim>& g, double lambda_product, double mu, int a, int i, int b, int j,
                      double grad_dot) {
  return g.volume * (lambda_product + mu * (g.gradient[a][j] * g.gradient[b][i] + (i == j ? grad_dot : 0.0)));
}

template <int Dim>
double gradient_dot(const SimplexGeometry<Dim>& g, int a, int b) {
  double sum = 0.0;
  for (int d = 0; d < Dim; ++d) sum += g.gradient[a][d] * g.gradient[b][d];
  return sum;
}

// The momentum element's elastic-like moduli: lambda = kappa_t - 2 mu / 3 and mu (c above).
inline double momentum_lambda(double mu, double bulk_tangent) { return bulk_tangent - 2.0 * mu / 3.0; }

// Momentum element: packed upper triangle of V B^T c B (size m = (Dim+1) Dim) and the
// internal-force part of the residual, r_a = -V sigma grad N_a.
template <int Dim>
void momentum_element(const SimplexGeometry<Dim>& g, const Tensor<Dim>& L, double pressure, double mu,
                      double bulk_tangent, double* packed_stiffness, double* residual) {
  constexpr int n = Dim + 1;
  constexpr int m = n * Dim;
  const double lambda = momentum_lambda(mu, bulk_tangent);
  for (int r = 0; r < m; ++r) {
    const int a = r / Dim, i = r % Dim;
    const double lambda_gradient = lambda * g.gradient[a][i];
    for (int c = r; c < m; ++c) {
      const int b = c / Dim, j = c % Dim;
      packed_stiffness[linalg::upper_index(m, r, c)] =
          momentum_entry<Dim>(g, lambda_gradient * g.gradient[b][j], mu, a, i, b, j, gradient_dot<Dim>(g, a, b));
    }
  }
  momentum_residual<Dim>(g, L, pressure, mu, residual);
}

struct PressureElementInput {
  double density = 0.0;
  double bulk_modulus = 0.0;
  double tau = 0.0;
  double dt = 0.0;
  // The element's volume change over the step, (V^{n+1} - V^n) / dt, on the positions of the
  // current iterate: the int div v of Q^T v, taken over the step (see volume rate below).
  double volume_rate = 0.0;
};

// Continuity element: packed upper triangle of H_e (size Dim+1) and F_e. `acceleration`:
// the element's mean of the nodal accelerations of the current iterate (a_h above).
template <int Dim>
void pressure_element(const SimplexGeometry<Dim>& g, const PressureElementInput& in, const Vec<Dim>& gravity,
                      const Vec<Dim>& acceleration, const std::array<double, Dim + 1>& p_old,
                      const std::array<double, Dim + 1>& p_rate_old, double* packed_matrix, double* rhs) {
  constexpr int n = Dim + 1;
  const double V = g.volume;
  const double lumped = V / n;
  const double mass = lumped / in.bulk_modulus;                           // M (lumped)
  const double mass_tau = lumped * in.tau * in.density / in.bulk_modulus; // M_tau (lumped)
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      double grad_dot = 0.0;
      for (int d = 0; d < Dim; ++d) grad_dot += g.gradient[a][d] * g.gradient[b][d];
      double value = in.tau * V * grad_dot;
      if (a == b) value += mass / in.dt + mass_tau / (in.dt * in.dt);
      packed_matrix[linalg::upper_index(n, a, b)] = value;
    }
    double body = 0.0;  // grad N_a . rho (g - a_h)
    for (int d = 0; d < Dim; ++d) body += g.gradient[a][d] * in.density * (gravity[d] - acceleration[d]);
    rhs[a] = mass / in.dt * p_old[a] + mass_tau / (in.dt * in.dt) * (p_old[a] + p_rate_old[a] * in.dt) -
             in.volume_rate / n + in.tau * V * body;
  }
}

// Free-surface face of an element (FIC boundary term of A.4 and A.6). The mass balance's
// boundary term is oint tau N r_m.n; with the normal momentum balance over the layer h_n/2
// next to the surface, n.div sigma ~ (2/h_n)(t_n - sigma_nn) = (2/h_n)(p - p_s), where
// p_s = 2 mu d_n - t_n is the pressure the traction-free condition asks for (t_n = 0 here)
// and d_n = n.eps_dot.n. The layer's inertia and weight stay in the interior term with the
// rest of the residual (pressure_element), so the face keeps the penalty only:
//   H_aa += int 2 tau/h_n N_a        F_a += int tau N_a (2/h_n) p_s
// (lumped on the face nodes), a Robin condition whose natural value is p - p_s =
// (h_n/2) r_m.n, zero for the exact flow. h_n is the element height over the face, Dim V / |F|.
template <int Dim>
void free_surface_face(double face_measure, double element_volume, double tau, double surface_pressure,
                       double* diagonal, double* rhs) {
  const double h_n = Dim * element_volume / face_measure;
  const double weight = face_measure / Dim;
  for (int a = 0; a < Dim; ++a) {
    diagonal[a] = 2.0 * tau / h_n * weight;
    rhs[a] = tau * weight * 2.0 / h_n * surface_pressure;
  }
}

}  // namespace slidewave::solver::fem
