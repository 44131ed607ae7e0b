// CG with the smoothed-aggregation AMG preconditioner: solves what CHOLMOD solves, and its
// iteration count grows far more slowly under mesh refinement than Jacobi-CG's, the reason
// it is offered for the scheme's systems (solver/linalg/amg.hpp).
#include "solver/linalg/amg.hpp"
#include "solver/linalg/linear_solver.hpp"
#include "solver/linalg/sparse_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace slidewave::solver::linalg {
namespace {

// Unit square, n x n cells split into right triangles: P1 Laplacian plus a lumped mass
// `mass` (the pressure matrix H's structure), on `block` unknowns per node. With block 2 the
// element matrix adds a grad-div term `bulk` (int div(u) div(w)), which couples the
// components as the bulk tangent does in the momentum matrix K. The elements of the right
// half (centroid x > 0.5) have their Laplacian and grad-div terms times `right_coefficient`
// (a viscosity jump between the two halves; the mass term is the same everywhere).
SparseMatrix square_matrix(int n, int block, double mass, double bulk, double right_coefficient = 1.0) {
  std::vector<std::array<std::int32_t, 3>> elements;
  std::vector<std::array<double, 2>> x(static_cast<std::size_t>((n + 1) * (n + 1)));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) x[static_cast<std::size_t>(j * (n + 1) + i)] = {double(i) / n, double(j) / n};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      elements.push_back({a, b, c});
      elements.push_back({a, c, d});
    }
  AssemblyPattern<3> pattern;
  pattern.build((n + 1) * (n + 1), block, elements);
  const int m = pattern.element_matrix_size();
  std::vector<double> values(elements.size() * static_cast<std::size_t>(pattern.element_upper_size()), 0.0);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& p0 = x[elements[e][0]];
    const auto& p1 = x[elements[e][1]];
    const auto& p2 = x[elements[e][2]];
    const double det = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]);
    const double area = 0.5 * std::abs(det);
    const double coefficient = (p0[0] + p1[0] + p2[0]) / 3.0 > 0.5 ? right_coefficient : 1.0;
    // Gradients of the barycentric coordinates.
    const std::array<std::array<double, 2>, 3> grad = {{{(p1[1] - p2[1]) / det, (p2[0] - p1[0]) / det},
                                                        {(p2[1] - p0[1]) / det, (p0[0] - p2[0]) / det},
                                                        {(p0[1] - p1[1]) / det, (p1[0] - p0[0]) / det}}};
    double* ke = values.data() + e * static_cast<std::size_t>(pattern.element_upper_size());
    for (int r = 0; r < m; ++r)
      for (int c = r; c < m; ++c) {
        const int a = r / block, i = r % block, b = c / block, j = c % block;
        double value = coefficient * bulk * area * grad[a][i] * grad[b][j];
        if (i == j)
          value += coefficient * area * (grad[a][0] * grad[b][0] + grad[a][1] * grad[b][1]) + (a == b ? mass * area / 3 : 0.0);
        ke[upper_index(m, r, c)] = value;
      }
  }
  SparseMatrix A = pattern.make_matrix();
  pattern.scatter(values, A);
  return A;
}

Vector right_hand_side(Eigen::Index size) {
  Vector b(size);
  for (Eigen::Index i = 0; i < size; ++i) b[i] = std::sin(0.37 * double(i)) + 0.5;
  return b;
}

struct Outcome {
  int iterations = 0;
  double error = 0.0;  // relative to the CHOLMOD solution
};

Outcome solve_both(const SparseMatrix& A, int block, double tolerance) {
  const Vector b = right_hand_side(A.rows());
  SolverSettings direct;
  direct.kind = SolverKind::cholmod;
  auto cholmod = make_linear_solver(direct);
  cholmod->analyze(A);
  cholmod->factorize(A);
  Vector reference;
  cholmod->solve(b, reference);

  SolverSettings settings;
  settings.kind = SolverKind::cg_amg;
  settings.block = block;
  settings.tolerance = tolerance;
  auto amg = make_linear_solver(settings);
  amg->analyze(A);
  amg->factorize(A);
  Vector x = Vector::Zero(A.rows());
  const auto stats = amg->solve(b, x);
  EXPECT_TRUE(stats.success);
  EXPECT_LE(stats.relative_residual, tolerance);
  return {stats.iterations, (x - reference).norm() / reference.norm()};
}

int jacobi_iterations(const SparseMatrix& A, double tolerance, int block = 1) {
  SolverSettings settings;
  settings.kind = SolverKind::cg_jacobi;
  settings.tolerance = tolerance;
  settings.max_iterations = 20000;
  settings.block = block;
  auto solver = make_linear_solver(settings);
  solver->analyze(A);
  solver->factorize(A);
  Vector x = Vector::Zero(A.rows());
  return solver->solve(right_hand_side(A.rows()), x).iterations;
}

TEST(AmgCg, PoissonIterationsGrowFarSlowerThanJacobi) {
  // Mass 1e-2 against the Laplacian: H's mass term is far smaller than its Laplacian on
  // the mesh scale, so the long modes are left to the coarse levels.
  const SparseMatrix coarse = square_matrix(48, 1, 1.0e-2, 0.0);
  const SparseMatrix fine = square_matrix(144, 1, 1.0e-2, 0.0);
  const auto on_coarse = solve_both(coarse, 1, 1.0e-10);
  const auto on_fine = solve_both(fine, 1, 1.0e-10);
  EXPECT_LT(on_coarse.error, 1.0e-7);
  EXPECT_LT(on_fine.error, 1.0e-7);
  // 9x the unknowns (2 -> 3 levels): measured 14 -> 24 iterations, where Jacobi-CG's grow
  // like 1/h (3x). Not yet flat: see bench/solver/README.md.
  EXPECT_LE(on_fine.iterations, 2 * on_coarse.iterations) << on_coarse.iterations << " " << on_fine.iterations;
  EXPECT_LE(on_fine.iterations, 30);
  EXPECT_GT(jacobi_iterations(fine, 1.0e-10), 8 * on_fine.iterations);
}

TEST(AmgCg, VectorProblemWithGradDivTerm) {
  // A grad-div term 10x the Laplacian and a mass term (the structure of K): the block
  // aggregation keeps the components of a node together. Measured 37 iterations.
  const auto outcome = solve_both(square_matrix(64, 2, 50.0, 10.0), 2, 1.0e-10);
  EXPECT_LT(outcome.error, 1.0e-7);
  EXPECT_LE(outcome.iterations, 60);
}

// The momentum matrix K of a slide in a lake (the Vajont case): a stiff body (rock, apparent
// viscosity up to 1e9 Pa s: the viscous and bulk-tangent terms dwarf the mass term) next to a
// soft one (water, 1e-3 Pa s: the mass term dominates, its nodes have no strong coupling).
// A viscosity jump of 1e6 across the middle of the square.
SparseMatrix stiff_body_in_water(int n) { return square_matrix(n, 2, 50.0, 10.0, 1.0e-6); }

TEST(AmgCg, ViscosityJumpSolvedInFewerIterationsThanJacobi) {
  const SparseMatrix A = stiff_body_in_water(48);
  const auto outcome = solve_both(A, 2, 1.0e-10);  // relative residual <= 1e-10, as Jacobi's
  EXPECT_LT(outcome.error, 1.0e-6);
  const int jacobi = jacobi_iterations(A, 1.0e-10, 2);
  // Measured: AMG-CG 34 iterations, Jacobi-CG 614 (the same with one-node aggregates).
  EXPECT_LT(5 * outcome.iterations, jacobi) << outcome.iterations << " against " << jacobi;
}

TEST(Amg, NodesWithoutStrongCouplingsAreLeftToTheSmoother) {
  // The soft half's nodes are solved by the Jacobi smoothing (their rows are nearly diagonal);
  // as one-node aggregates they made the coarse level as large as half the fine one and CG's
  // V-cycle several times as costly (Vajont medium K: operator complexity 5.5 against 1.13,
  // 0.41 against 0.06 s per V-cycle). Left out, the coarse levels hold the stiff half.
  const SparseMatrix A = stiff_body_in_water(48);
  AmgSettings settings;
  settings.block = 2;
  settings.aggregate_isolated = false;
  SmoothedAggregationAmg amg;
  amg.setup(A, settings);
  ASSERT_GE(amg.level_count(), 2);
  EXPECT_LT(amg.operator_complexity(), 1.5);
  // Measured: 306 coarse unknowns of 4802, complexity 1.08; with one-node aggregates 2658
  // and 3.54.
  EXPECT_LT(amg.level_rows(1), A.rows() / 8) << amg.level_rows(1) << " of " << A.rows();
}

// An AMG-CG solver to 1e-10 with its hierarchy built on A; `reuse` keeps that hierarchy
// through later factorize() calls while it fits (SolverSettings::reuse_preconditioner).
std::unique_ptr<LinearSolver> amg_solver_on(const SparseMatrix& A, bool reuse) {
  SolverSettings settings;
  settings.kind = SolverKind::cg_amg;
  settings.tolerance = 1.0e-10;
  settings.reuse_preconditioner = reuse;
  auto solver = make_linear_solver(settings);
  solver->analyze(A);
  solver->factorize(A);
  return solver;
}

TEST(AmgCg, ReusedPreconditionerStillSolvesTheCurrentMatrix) {
  SparseMatrix A = square_matrix(40, 1, 1.0, 0.0);
  const Vector b = right_hand_side(A.rows());
  auto solver = amg_solver_on(A, true);
  Vector x = Vector::Zero(A.rows());
  const int fresh = solver->solve(b, x).iterations;
  // New values on the same pattern (5x the mass term, a larger change than between two
  // nonlinear iterations): the operator is the new one, the hierarchy the old one.
  const SparseMatrix changed = square_matrix(40, 1, 5.0, 0.0);
  solver->factorize(changed);
  Vector y = Vector::Zero(A.rows());
  const auto stats = solver->solve(b, y);
  ASSERT_TRUE(stats.success);
  EXPECT_LT((changed * y - b).norm() / b.norm(), 1.0e-9);
  EXPECT_LE(stats.iterations, 3 * fresh);
}

// A kept hierarchy that no longer fits (the rows and columns rescaled by factors of 1 to 4: its coarse
// operators are off by as much) costs iterations once; the next factorize() builds the
// hierarchy of the current matrix, which then solves in the iterations of a fresh one.
TEST(AmgCg, KeptHierarchyIsRebuiltWhenItNoLongerFits) {
  const SparseMatrix A = square_matrix(40, 1, 1.0e-3, 0.0);
  Vector scale(A.rows());
  for (Eigen::Index i = 0; i < scale.size(); ++i) scale[i] = std::pow(10.0, 0.6 * (0.5 + 0.5 * std::sin(1.7 * double(i))));
  const SparseMatrix changed = scale.asDiagonal() * A * scale.asDiagonal();
  const Vector b = right_hand_side(A.rows());
  auto fresh = amg_solver_on(changed, false);
  Vector x = Vector::Zero(A.rows());
  const int fresh_iterations = fresh->solve(b, x).iterations;

  auto solver = amg_solver_on(A, true);
  Vector y = Vector::Zero(A.rows());
  const int first = solver->solve(b, y).iterations;
  solver->factorize(changed);
  y.setZero();
  const auto kept = solver->solve(b, y);
  // CG's own residual reached 1e-10; the true one drifts from it by rounding over the ~170
  // iterations on this matrix (its mass term is 1e-3 of the Laplacian's scale).
  EXPECT_LT((changed * y - b).norm() / b.norm(), 1.0e-7);
  EXPECT_GT(kept.iterations, 2 * first + 4) << "fresh on the changed matrix: " << fresh_iterations;
  solver->factorize(changed);
  y.setZero();
  const auto rebuilt = solver->solve(b, y);
  ASSERT_TRUE(rebuilt.success);
  EXPECT_EQ(rebuilt.iterations, fresh_iterations);
  EXPECT_LT((y - x).norm() / x.norm(), 1.0e-12);
}

TEST(AmgCg, ZeroRightHandSideGivesZero) {
  const SparseMatrix A = square_matrix(8, 1, 1.0, 0.0);
  SolverSettings settings;
  settings.kind = SolverKind::cg_amg;
  auto solver = make_linear_solver(settings);
  solver->analyze(A);
  solver->factorize(A);
  Vector x = Vector::Ones(A.rows());
  const auto stats = solver->solve(Vector::Zero(A.rows()), x);
  EXPECT_TRUE(stats.success);
  EXPECT_EQ(x.norm(), 0.0);
}

}  // namespace
}  // namespace slidewave::solver::linalg
