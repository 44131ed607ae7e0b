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
  cg_amg,                     // CG preconditioned by smoothed-aggregation AMG (amg.hpp)
  automatic,                  // "auto": cholmod below automatic_amg_min_rows unknowns, cg_amg from there
};

// "auto" chooses per pattern (at each analyze(), so a restarted run chooses as the
// uninterrupted one did): cholmod below this many unknowns, cg_amg from there on. Measured on
// the 3D pressure matrix H of bench/solver's column (bench/solver/README.md, session 7), with
// the AMG hierarchy kept across a step's iterations (SolverSettings::reuse_preconditioner):
// AMG-CG took 23-26% less CPU per step than CHOLMOD at 3.4k, 5.4k and 11k nodes on 1 thread,
// and its set-up and solves run on both threads where CHOLMOD's small factors run on one
// (11k, 2 threads: main thread 0.49 s against 0.88 s per step). The bound stays above the
// cases run today (at most ~9k nodes), whose validated results CHOLMOD keeps as they were;
// lowering it is for a session that regenerates the validation. At 53k AMG-CG took 37% less
// CPU per step and 3 kB less per node even rebuilt every iteration (session 6).
inline constexpr int automatic_amg_min_rows = 10000;

struct SolverSettings {
  SolverKind kind = SolverKind::cg_jacobi;
  double tolerance = 1.0e-9;  // relative residual of iterative solvers
  int max_iterations = 2000;
  int block = 1;              // unknowns per node (AMG aggregates nodes)
  // cg_amg: factorize() on a matrix of the pattern of the last analyze() only updates the
  // finest operator (and its smoother) and keeps the coarse levels built at the first
  // factorize() after analyze(), until a solve needs too many iterations (linear_solver.cpp).
  // Within a PFEM step the matrices change little between nonlinear iterations, so the
  // hierarchy of the first one serves them all (the solves stay exact to the tolerance: only
  // the iteration count can grow). Measured on bench/solver's 3D column at 53k nodes (H by
  // AMG-CG, 7 nonlinear iterations per step, 1 thread): 7.9 CG iterations per H solve either
  // way, 4.65 -> 1.73 s of H per step, CPU per step 5.70 -> 4.67 s (bench/solver/README.md).
  // The other backends ignore it (Jacobi and IC are rebuilt: they cost a pass over A).
  bool reuse_preconditioner = true;
  // cholmod: keep the numeric factor across the matrices of one pattern and solve them by
  // CG preconditioned with it, to `tolerance`, refactorizing when it no longer serves
  // (linear_solver.cpp). Off: one factorization per factorize() and exact solves.
  bool reuse_factorization = false;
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
  // Frees the factor or preconditioner of the last pattern; analyze() must follow. Called
  // before a new mesh's arrays are allocated, so that the old factor (at 11k 3D nodes, 172 MB
  // for K) is not alive next to them and the remesher's triangulation (bench/solver/README.md).
  virtual void release() {}
  // The relative residual of the next solves (iterative backends and the kept CHOLMOD
  // factor's CG; an exact direct solve ignores it): the scheme loosens it when the
  // nonlinear iteration's own increment is far above its tolerance (two_step_scheme.cpp).
  virtual void set_tolerance(double /*tolerance*/) {}
  virtual std::string name() const = 0;
};

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings);

// "cg_jacobi", "cg_ic", "cholmod", "cg_amg", "auto" -> kind; throws std::invalid_argument on other names.
SolverKind solver_kind_from_name(const std::string& name);

}  // namespace slidewave::solver::linalg
