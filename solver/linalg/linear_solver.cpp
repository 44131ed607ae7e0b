#include "solver/linalg/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <stdexcept>

namespace slidewave::solver::linalg {
namespace {

// Conjugate gradients on the full symmetric matrix (Lower|Upper lets Eigen run the
// matrix-vector product on all OpenMP threads for row-major storage).
template <typename Preconditioner>
class EigenCg final : public LinearSolver {
 public:
  EigenCg(const SolverSettings& settings, std::string name) : name_(std::move(name)) {
    cg_.setTolerance(settings.tolerance);
    cg_.setMaxIterations(settings.max_iterations);
  }
  void analyze(const SparseMatrix& matrix) override { cg_.analyzePattern(matrix); }
  void factorize(const SparseMatrix& matrix) override { cg_.factorize(matrix); }
  SolveStats solve(const Vector& rhs, Vector& solution) override {
    if (solution.size() != rhs.size()) solution.setZero(rhs.size());
    solution = cg_.solveWithGuess(rhs, solution);
    SolveStats stats;
    stats.iterations = static_cast<int>(cg_.iterations());
    stats.relative_residual = cg_.error();
    stats.success = cg_.info() == Eigen::Success;
    return stats;
  }
  std::string name() const override { return name_; }

 private:
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
  std::string name_;
};

// CHOLMOD reads a column-major lower triangle; our row-major symmetric matrix viewed
// column-major is its own transpose, i.e. the same matrix: the values are copied as they are.
class Cholmod final : public LinearSolver {
 public:
  void analyze(const SparseMatrix& matrix) override {
    copy_ = as_column_major(matrix);
    solver_.analyzePattern(copy_);
  }
  void factorize(const SparseMatrix& matrix) override {
    // Same pattern as at analyze(): only the values are copied.
    std::copy(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), copy_.valuePtr());
    solver_.factorize(copy_);
  }
  SolveStats solve(const Vector& rhs, Vector& solution) override {
    SolveStats stats;
    stats.iterations = 1;
    stats.success = solver_.info() == Eigen::Success;
    if (stats.success) solution = solver_.solve(rhs);
    stats.success = stats.success && solver_.info() == Eigen::Success;
    return stats;
  }
  std::string name() const override { return "cholmod"; }

 private:
  using ColumnMajor = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static Eigen::Map<const ColumnMajor> as_column_major(const SparseMatrix& m) {
    return Eigen::Map<const ColumnMajor>(m.rows(), m.cols(), m.nonZeros(), m.outerIndexPtr(),
                                         m.innerIndexPtr(), m.valuePtr());
  }
  ColumnMajor copy_;
  Eigen::CholmodSupernodalLLT<ColumnMajor, Eigen::Upper> solver_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings) {
  switch (settings.kind) {
    case SolverKind::cg_jacobi:
      return std::make_unique<EigenCg<Eigen::DiagonalPreconditioner<double>>>(settings, "cg_jacobi");
    case SolverKind::cg_incomplete_cholesky:
      return std::make_unique<EigenCg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>>(
          settings, "cg_ic");
    case SolverKind::cholmod:
      return std::make_unique<Cholmod>();
  }
  throw std::invalid_argument("unknown linear solver kind");
}

SolverKind solver_kind_from_name(const std::string& name) {
  if (name == "cg_jacobi") return SolverKind::cg_jacobi;
  if (name == "cg_ic") return SolverKind::cg_incomplete_cholesky;
  if (name == "cholmod") return SolverKind::cholmod;
  throw std::invalid_argument("unknown linear solver '" + name + "' (expected cg_jacobi, cg_ic or cholmod)");
}

}  // namespace slidewave::solver::linalg
