#include "solver/linalg/linear_solver.hpp"

#include "solver/linalg/amg.hpp"
#include "solver/linalg/parallel_sparse.hpp"
#include "solver/linalg/thread_limit.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace slidewave::solver::linalg {
namespace {

// Preconditioned conjugate gradients on A from the initial guess in x, to
// `tolerance` ||rhs|| in at most `max_iterations`; `precondition(r, z)` sets z = M^-1 r.
// Own loop rather than Eigen's CG, for preconditioners outside Eigen's concept (a kept
// CHOLMOD factor, the AMG V-cycle, which Eigen would make copy the matrix). The dot
// products are Eigen's (serial, so results do not depend on the thread count); the
// matrix-vector products run on all OpenMP threads on large matrices (multiply()).
template <typename Precondition>
SolveStats preconditioned_cg(const SparseMatrix& A, const Vector& rhs, Vector& x, double tolerance, int max_iterations,
                             Precondition&& precondition) {
  SolveStats stats;
  stats.iterations = 0;
  if (x.size() != rhs.size()) x.setZero(rhs.size());
  const double rhs_norm = rhs.norm();
  if (!(rhs_norm > 0.0)) {
    x.setZero();
    return stats;
  }
  const double target = tolerance * rhs_norm;
  Vector r = rhs, z(rhs.size()), Ap(rhs.size());
  multiply(A, x, r, Accumulate::subtract);
  double r_norm = r.norm();
  precondition(r, z);
  Vector p = z;
  double rz = r.dot(z);
  while (r_norm > target && stats.iterations < max_iterations) {
    multiply(A, p, Ap, Accumulate::assign);
    const double pAp = p.dot(Ap);
    if (!(pAp > 0.0)) break;  // not SPD, or breakdown: reported as a failure below
    const double alpha = rz / pAp;
    x += alpha * p;
    r -= alpha * Ap;
    r_norm = r.norm();
    ++stats.iterations;
    if (r_norm <= target) break;
    precondition(r, z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  stats.relative_residual = r_norm / rhs_norm;
  stats.success = r_norm <= target && x.allFinite();
  return stats;
}

// Eigen's diagonal (Jacobi) preconditioner with its set-up on all OpenMP threads: the same
// rule and values (bitwise the same solves), one row per iteration. Eigen's loop is serial; at
// 11k 3D nodes, 2 threads, it was 1.9% of the samples, all on the main thread (K is factorized
// every nonlinear iteration), the largest serial item after CGAL's insertion.
class ParallelDiagonalPreconditioner : public Eigen::DiagonalPreconditioner<double> {
 public:
  ParallelDiagonalPreconditioner() = default;
  template <typename MatType>
  explicit ParallelDiagonalPreconditioner(const MatType& mat) {
    compute(mat);
  }
  template <typename MatType>
  ParallelDiagonalPreconditioner& factorize(const MatType& mat) {
    m_invdiag.resize(mat.cols());
    const int outer = static_cast<int>(mat.outerSize());
#pragma omp parallel for schedule(static)
    for (int j = 0; j < outer; ++j) {
      typename MatType::InnerIterator it(mat, j);
      while (it && it.index() != j) ++it;
      m_invdiag(j) = it && it.index() == j && it.value() != 0.0 ? 1.0 / it.value() : 1.0;
    }
    m_isInitialized = true;
    return *this;
  }
  template <typename MatType>
  ParallelDiagonalPreconditioner& compute(const MatType& mat) {
    return factorize(mat);
  }
};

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
  void set_tolerance(double tolerance) override { cg_.setTolerance(tolerance); }
  std::string name() const override { return name_; }

 private:
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
  std::string name_;
};

// CHOLMOD reads a column-major lower triangle; our row-major symmetric matrix viewed
// column-major is its own transpose, i.e. the same matrix: the values are copied as they are.
//
// With reuse_factorization, the numeric factor is kept for the later matrices of the same
// pattern (the nonlinear iterations of a step), and a solve is conjugate gradients on the
// current matrix preconditioned by that factor, to the relative residual `tolerance`: a
// triangular solve pair per iteration instead of a factorization, which costs 20-30 such
// solves on the 3D momentum matrix (bench/solver/README.md). The factor is refreshed at the
// next factorize() when a solve needed more than refresh_iterations; when CG does not
// converge in stale_iteration_limit iterations (matrices that change a lot between
// iterations, e.g. elements close to flat), the solve is redone with a fresh factor and the
// backend factorizes every time until the next analyze().
class Cholmod final : public LinearSolver {
 public:
  explicit Cholmod(const SolverSettings& settings) : settings_(settings) {}
  // An empty system (every fluid node has left the domain) is solved by the empty vector:
  // CHOLMOD refuses to analyze it, and Eigen's factorize() after a failed analysis
  // dereferences the missing factor (a crash instead of a failed step).
  void analyze(const SparseMatrix& matrix) override {
    release();
    copy_ = as_column_major(matrix);
    if (copy_.rows() == 0) return;
    solver_.emplace();
    with_caller_thread_limit([&] { solver_->analyzePattern(copy_); });
    analyzed_ = solver_->info() == Eigen::Success;
    threads_ = solver_->cholmod().fl < min_threaded_flops ? 1 : omp_get_max_threads();
  }
  void release() override {
    solver_.reset();
    ColumnMajor().swap(copy_);
    analyzed_ = factored_ = refresh_ = gave_up_ = false;
  }
  void factorize(const SparseMatrix& matrix) override {
    matrix_ = &matrix;
    if (!analyzed_) return;
    if (reusing() && factored_ && !refresh_) return;
    refactorize();
  }
  SolveStats solve(const Vector& rhs, Vector& solution) override {
    SolveStats stats;
    stats.iterations = 1;
    if (copy_.rows() == 0) {
      solution.resize(0);
      return stats;
    }
    if (!analyzed_ || !factored_) {
      stats.success = false;
      return stats;
    }
    int stale_iterations = 0;
    if (reusing() && stale()) {
      stats = cg_on_stale_factor(rhs, solution);
      if (stats.success) {
        refresh_ = stats.iterations > refresh_iterations;
        return stats;
      }
      stale_iterations = stats.iterations;
      gave_up_ = true;
      refactorize();
      if (!factored_) return stats;
    }
    with_thread_limit(threads_, [&] { solution = solver_->solve(rhs); });
    stats.iterations = stale_iterations + 1;
    stats.relative_residual = 0.0;
    stats.success = solver_->info() == Eigen::Success;
    return stats;
  }
  void set_tolerance(double tolerance) override { settings_.tolerance = tolerance; }
  std::string name() const override { return "cholmod"; }

 private:
  static constexpr int refresh_iterations = 4;
  // Factorizations of fewer flops (CHOLMOD's count from the analysis) run on one thread.
  // Why: each supernode's BLAS calls (dgemm, dsyrk, dtrsm, dpotrf: OpenBLAS's OpenMP build)
  // open a parallel region, and with passive waits every region wakes the other thread
  // through the kernel. On small factors that costs more than the second thread gives: the
  // Vajont demo (4.1k nodes, K 2.2e8 flops, H 8e6) ran 2-3.5x slower on 2 threads than on
  // 1, with a quarter of its time in futex calls (bench/solver/README.md). 2D 10k: K 2e8, H
  // 2e7; 3D 11k: H 5.8e8 (as fast on 1 thread as on 2), K 1.8e10 (threads pay).
  static constexpr double min_threaded_flops = 1.0e9;
  static constexpr int stale_iteration_limit = 10;
  using ColumnMajor = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static Eigen::Map<const ColumnMajor> as_column_major(const SparseMatrix& m) {
    return Eigen::Map<const ColumnMajor>(m.rows(), m.cols(), m.nonZeros(), m.outerIndexPtr(),
                                         m.innerIndexPtr(), m.valuePtr());
  }
  bool reusing() const { return settings_.reuse_factorization && !gave_up_; }
  // Same pattern as at analyze(): only the values are copied.
  void refactorize() {
    std::copy(matrix_->valuePtr(), matrix_->valuePtr() + matrix_->nonZeros(), copy_.valuePtr());
    with_thread_limit(threads_, [&] { solver_->factorize(copy_); });
    factored_ = solver_->info() == Eigen::Success;
    refresh_ = false;
  }
  // The factor is of other values than the matrix of the last factorize().
  bool stale() const {
    return !std::equal(matrix_->valuePtr(), matrix_->valuePtr() + matrix_->nonZeros(), copy_.valuePtr());
  }
  // CG from the initial guess in `x`, preconditioned by the factor.
  SolveStats cg_on_stale_factor(const Vector& rhs, Vector& x) const {
    return preconditioned_cg(*matrix_, rhs, x, settings_.tolerance, stale_iteration_limit,
                             [&](const Vector& r, Vector& z) { with_thread_limit(threads_, [&] { z = solver_->solve(r); }); });
  }

  SolverSettings settings_;
  const SparseMatrix* matrix_ = nullptr;
  ColumnMajor copy_;  // the pattern, and the values of the factor
  bool analyzed_ = false, factored_ = false;
  int threads_ = 1;  // of the factorization and solves of this pattern (min_threaded_flops)
  bool refresh_ = false;  // refactorize at the next factorize()
  bool gave_up_ = false;  // the stale factor failed on this pattern: factorize every time
  // Absent until analyze() and after release(): its destructor frees the factor.
  std::optional<Eigen::CholmodSupernodalLLT<ColumnMajor, Eigen::Upper>> solver_;
};

// Preconditioned conjugate gradients with an AMG V-cycle (preconditioned_cg above: Eigen's
// preconditioner concept copies the matrix at factorize(), and the AMG needs the block size).
// With reuse_preconditioner the hierarchy of the first matrix of a pattern serves the later
// ones (update_finest) until a solve needs more than twice the iterations of the first solve
// on a fresh hierarchy (plus 4): the next factorize() then builds it again. A solve that does
// not converge on a kept hierarchy is redone on a fresh one.
class AmgCg final : public LinearSolver {
 public:
  explicit AmgCg(const SolverSettings& settings) : settings_(settings) {
    amg_settings_.block = settings.block;
    amg_settings_.aggregate_isolated = settings.block == 1;
  }
  void analyze(const SparseMatrix&) override { preconditioned_ = false; }
  void release() override {
    amg_.clear();
    preconditioned_ = false;
  }
  void factorize(const SparseMatrix& matrix) override {
    matrix_ = &matrix;
    if (preconditioned_ && settings_.reuse_preconditioner && !rebuild_) {
      amg_.update_finest(matrix);
      kept_ = true;
    } else {
      set_up();
    }
  }
  SolveStats solve(const Vector& rhs, Vector& x) override {
    auto stats = cg(rhs, x);
    if (!kept_) {
      fresh_iterations_ = stats.iterations;
      return stats;
    }
    if (!stats.success) {
      const int spent = stats.iterations;
      set_up();
      stats = cg(rhs, x);
      fresh_iterations_ = stats.iterations;
      stats.iterations += spent;
      return stats;
    }
    rebuild_ = stats.iterations > 2 * fresh_iterations_ + 4;
    return stats;
  }
  void set_tolerance(double tolerance) override { settings_.tolerance = tolerance; }
  std::string name() const override { return "cg_amg"; }

 private:
  void set_up() {
    amg_.setup(*matrix_, amg_settings_);
    preconditioned_ = true;
    kept_ = rebuild_ = false;
  }
  SolveStats cg(const Vector& rhs, Vector& x) const {
    return preconditioned_cg(*matrix_, rhs, x, settings_.tolerance, settings_.max_iterations,
                             [&](const Vector& r, Vector& z) { amg_.apply(r, z); });
  }

  SolverSettings settings_;
  AmgSettings amg_settings_;
  SmoothedAggregationAmg amg_;
  const SparseMatrix* matrix_ = nullptr;
  bool preconditioned_ = false;
  bool kept_ = false;          // the hierarchy is of an earlier matrix (update_finest)
  bool rebuild_ = false;       // a solve on the kept hierarchy took too many iterations
  int fresh_iterations_ = 0;   // of the first solve on the present hierarchy
};

// "auto": the backend of each pattern by its size (automatic_amg_min_rows), rebuilt only
// when the choice changes. Both backends start afresh at analyze() anyway.
class SizeChosen final : public LinearSolver {
 public:
  explicit SizeChosen(const SolverSettings& settings) : settings_(settings) {}
  void analyze(const SparseMatrix& matrix) override {
    const SolverKind kind = matrix.rows() < automatic_amg_min_rows ? SolverKind::cholmod : SolverKind::cg_amg;
    if (!chosen_ || kind != kind_) {
      chosen_.reset();  // the old backend's factor is freed before the new one allocates
      auto settings = settings_;
      settings.kind = kind;
      chosen_ = make_linear_solver(settings);
      kind_ = kind;
    }
    chosen_->analyze(matrix);
  }
  void factorize(const SparseMatrix& matrix) override { chosen_->factorize(matrix); }
  SolveStats solve(const Vector& rhs, Vector& solution) override { return chosen_->solve(rhs, solution); }
  void release() override {
    if (chosen_) chosen_->release();
  }
  void set_tolerance(double tolerance) override {
    settings_.tolerance = tolerance;
    if (chosen_) chosen_->set_tolerance(tolerance);
  }
  std::string name() const override { return chosen_ ? "auto (" + chosen_->name() + ")" : "auto"; }

 private:
  SolverSettings settings_;
  SolverKind kind_ = SolverKind::cholmod;
  std::unique_ptr<LinearSolver> chosen_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings) {
  switch (settings.kind) {
    case SolverKind::cg_jacobi:
      return std::make_unique<EigenCg<ParallelDiagonalPreconditioner>>(settings, "cg_jacobi");
    case SolverKind::cg_incomplete_cholesky:
      return std::make_unique<EigenCg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>>(
          settings, "cg_ic");
    case SolverKind::cholmod:
      return std::make_unique<Cholmod>(settings);
    case SolverKind::cg_amg:
      return std::make_unique<AmgCg>(settings);
    case SolverKind::automatic:
      return std::make_unique<SizeChosen>(settings);
  }
  throw std::invalid_argument("unknown linear solver kind");
}

SolverKind solver_kind_from_name(const std::string& name) {
  if (name == "cg_jacobi") return SolverKind::cg_jacobi;
  if (name == "cg_ic") return SolverKind::cg_incomplete_cholesky;
  if (name == "cholmod") return SolverKind::cholmod;
  if (name == "cg_amg") return SolverKind::cg_amg;
  if (name == "auto") return SolverKind::automatic;
  throw std::invalid_argument("unknown linear solver '" + name + "' (expected cg_jacobi, cg_ic, cholmod, cg_amg or auto)");
}

}  // namespace slidewave::solver::linalg
