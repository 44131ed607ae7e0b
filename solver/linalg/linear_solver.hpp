// Linear solvers for the symmetric positive definite systems of the two-step scheme,
// behind one interface so that a distributed backend can plug in later.
//
// Life cycle, matching how the scheme uses them:
//   analyze(A)   once per mesh (new sparsity pattern): orderings, symbolic factorization
//   factorize(A) once per nonlinear iteration (same pattern, new values)
//   solve(b, x)  x holds the initial guess on entry (iterative backends warm-start)
#pragma once

#include "solver/linalg/sparse_pattern.hpp"

#include <memory>
#include <string>

namespace slidewave::solver::linalg {

enum class SolverKind {
  cg_jacobi,                  // Eigen CG, diagonal preconditioner
  cg_incomplete_cholesky,     // Eigen CG, IC with AMD ordering
  cholmod,                    // SuiteSparse CHOLMOD supernodal Cholesky (direct)
};

struct SolverSettings {
  SolverKind kind = SolverKind::cg_jacobi;
  double tolerance = 1.0e-9;  // relative residual of iterative solvers
  int max_iterations = 2000;
};

struct SolveStats {
  int iterations = 0;         // 1 for direct solves
  double relative_residual = 0.0;
  bool success = true;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual void analyze(const SparseMatrix& matrix) = 0;
  virtual void factorize(const SparseMatrix& matrix) = 0;
  virtual SolveStats solve(const Vector& rhs, Vector& solution) = 0;
  virtual std::string name() const = 0;
};

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings);

// "cg_jacobi", "cg_ic", "cholmod" -> kind; throws std::invalid_argument on other names.
SolverKind solver_kind_from_name(const std::string& name);

}  // namespace slidewave::solver::linalg
