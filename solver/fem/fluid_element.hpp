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
//   L_tau = int tau grad N . grad N, Q^T v = int N div v,
//   f_tau = int tau grad N . rho g  +  boundary terms on free-surface faces (face kernel).
// The sign of the body-force term is the one for which hydrostatics (grad p = rho g) is
// an exact discrete solution: int tau grad N . (grad p - rho g) = 0.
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

// Momentum element: packed upper triangle of V B^T c B (size m = (Dim+1) Dim) and the
// internal-force part of the residual, r_a = -V sigma grad N_a.
template <int Dim>
void momentum_element(const SimplexGeometry<Dim>& g, const Tensor<Dim>& L, double pressure, double mu,
                      double bulk_tangent, double* packed_stiffness, double* residual) {
  constexpr int n = Dim + 1;
  constexpr int m = n * Dim;
  const double V = g.volume;
  const double lambda = bulk_tangent - 2.0 * mu / 3.0;
  for (int r = 0; r < m; ++r) {
    const int a = r / Dim, i = r % Dim;
    for (int c = r; c < m; ++c) {
      const int b = c / Dim, j = c % Dim;
      double grad_dot = 0.0;
      for (int d = 0; d < Dim; ++d) grad_dot += g.gradient[a][d] * g.gradient[b][d];
      const double value = lambda * g.gradient[a][i] * g.gradient[b][j] +
                           mu * (g.gradient[a][j] * g.gradient[b][i] + (i == j ? grad_dot : 0.0));
      packed_stiffness[linalg::upper_index(m, r, c)] = V * value;
    }
  }
  const Tensor<Dim> s = deviatoric_stress<Dim>(L, mu);
  for (int a = 0; a < n; ++a)
    for (int i = 0; i < Dim; ++i) {
      double force = 0.0;
      for (int j = 0; j < Dim; ++j) force += (s[i][j] - (i == j ? pressure : 0.0)) * g.gradient[a][j];
      residual[a * Dim + i] = -V * force;
    }
}

struct PressureElementInput {
  double density = 0.0;
  double bulk_modulus = 0.0;
  double tau = 0.0;
  double dt = 0.0;
  double divergence = 0.0;   // div v of the current velocity iterate
};

// Continuity element: packed upper triangle of H_e (size Dim+1) and F_e.
template <int Dim>
void pressure_element(const SimplexGeometry<Dim>& g, const PressureElementInput& in, const Vec<Dim>& gravity,
                      const std::array<double, Dim + 1>& p_old, const std::array<double, Dim + 1>& p_rate_old,
                      double* packed_matrix, double* rhs) {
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
    double body = 0.0;
    for (int d = 0; d < Dim; ++d) body += g.gradient[a][d] * in.density * gravity[d];
    rhs[a] = mass / in.dt * p_old[a] + mass_tau / (in.dt * in.dt) * (p_old[a] + p_rate_old[a] * in.dt) -
             lumped * in.divergence + in.tau * V * body;
  }
}

// Free-surface face of an element (FIC boundary terms of A.4 and A.6). With the normal
// momentum balance over the layer h_n/2 next to the surface, n.(grad p - rho g) is
// replaced by (2/h_n)(p_s - p) - rho a_n, where p_s = 2 mu d_n - t_n is the pressure
// the traction-free condition asks for (t_n = 0 here) and d_n = n.eps_dot.n. This gives
//   H_aa += int 2 tau/h_n N_a        F_a += int tau N_a [(2/h_n) p_s - rho a_n]
// (lumped on the face nodes). h_n is the element height over the face, Dim V / |F|.
template <int Dim>
void free_surface_face(double face_measure, double element_volume, double tau, double density,
                       double surface_pressure, const std::array<double, Dim>& normal_acceleration,
                       double* diagonal, double* rhs) {
  const double h_n = Dim * element_volume / face_measure;
  const double weight = face_measure / Dim;
  for (int a = 0; a < Dim; ++a) {
    diagonal[a] = 2.0 * tau / h_n * weight;
    rhs[a] = tau * weight * (2.0 / h_n * surface_pressure - density * normal_acceleration[a]);
  }
}

}  // namespace slidewave::solver::fem
