// Assembly pattern and linear solvers: all backends solve the same SPD system, and the
// assembly is bitwise independent of the thread count.
#include "solver/linalg/linear_solver.hpp"
#include "solver/linalg/sparse_pattern.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

namespace slidewave::solver::linalg {
namespace {

// A structured triangulation of n x n cells; element matrices: a P1 Laplacian plus a
// mass-like diagonal (SPD), with `block` copies of it per node.
struct Problem {
  int n_nodes = 0;
  std::vector<std::array<std::int32_t, 3>> elements;
};

Problem grid(int n) {
  Problem problem;
  problem.n_nodes = (n + 1) * (n + 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      problem.elements.push_back({a, b, c});
      problem.elements.push_back({a, c, d});
    }
  return problem;
}

std::vector<double> element_values(const AssemblyPattern<3>& pattern, unsigned seed) {
  const int m = pattern.element_matrix_size();
  std::vector<double> values(static_cast<std::size_t>(pattern.element_count()) * pattern.element_upper_size());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.9, 1.1);
  for (int e = 0; e < pattern.element_count(); ++e) {
    double* ke = values.data() + static_cast<std::size_t>(e) * pattern.element_upper_size();
    const double s = jitter(rng);
    for (int r = 0; r < m; ++r)
      for (int c = r; c < m; ++c) {
        const bool same_component = r % pattern.block() == c % pattern.block();
        ke[upper_index(m, r, c)] = !same_component ? 0.0 : (r == c ? 2.0 * s + 0.1 : -s);
      }
  }
  return values;
}

TEST(AssemblyPattern, ScatterIsSymmetricAndIndependentOfThreads) {
  const auto problem = grid(12);
  AssemblyPattern<3> pattern;
  omp_set_num_threads(1);
  pattern.build(problem.n_nodes, 2, problem.elements);
  auto A1 = pattern.make_matrix();
  pattern.scatter(element_values(pattern, 1), A1);
  omp_set_num_threads(2);
  AssemblyPattern<3> pattern2;
  pattern2.build(problem.n_nodes, 2, problem.elements);
  auto A2 = pattern2.make_matrix();
  pattern2.scatter(element_values(pattern2, 1), A2);
  ASSERT_EQ(A1.nonZeros(), A2.nonZeros());
  for (int k = 0; k < A1.nonZeros(); ++k) ASSERT_EQ(A1.valuePtr()[k], A2.valuePtr()[k]);
  const SparseMatrix transpose = A1.transpose();
  EXPECT_NEAR((A1 - transpose).norm(), 0.0, 1e-14);
  // Row sums of the Laplacian part vanish; what is left is the 0.1 diagonal per element.
  EXPECT_GT(A1.diagonal().minCoeff(), 0.0);
}

TEST(LinearSolvers, AllBackendsAgree) {
  const auto problem = grid(20);
  AssemblyPattern<3> pattern;
  pattern.build(problem.n_nodes, 1, problem.elements);
  auto A = pattern.make_matrix();
  pattern.scatter(element_values(pattern, 5), A);
  Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
  Vector reference;
  for (auto kind : {SolverKind::cholmod, SolverKind::cg_jacobi, SolverKind::cg_incomplete_cholesky}) {
    SolverSettings settings;
    settings.kind = kind;
    settings.tolerance = 1e-12;
    auto solver = make_linear_solver(settings);
    solver->analyze(A);
    solver->factorize(A);
    Vector x = Vector::Zero(A.rows());
    const auto stats = solver->solve(b, x);
    ASSERT_TRUE(stats.success) << solver->name();
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-9) << solver->name();
    if (reference.size() == 0) reference = x;
    EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8) << solver->name();
    // Refactorize with new values on the same pattern (the per-iteration path).
    A *= 2.0;
    solver->factorize(A);
    Vector y = Vector::Zero(A.rows());
    solver->solve(b, y);
    EXPECT_LT((2.0 * y - reference).norm() / reference.norm(), 1e-8) << solver->name();
    A *= 0.5;
  }
  EXPECT_THROW(solver_kind_from_name("lu"), std::invalid_argument);
}

}  // namespace
}  // namespace slidewave::solver::linalg
