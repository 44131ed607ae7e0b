// Smoothed-aggregation algebraic multigrid (Vanek, Mandel and Brezina 1996), used as the
// preconditioner of conjugate gradients for the scheme's two SPD systems:
//   - the pressure matrix H, a Laplacian (tau-weighted) plus a small mass term;
//   - the momentum matrix K, a mass term plus viscous and bulk-tangent (grad-div) terms,
//     with Dim unknowns per node.
// Why this and not incomplete Cholesky or a direct solve: the cost of a V-cycle is a few
// sparse matrix-vector products and the number of CG iterations stays nearly constant as
// the mesh is refined, so the cost per node of a solve stays flat from 10k to 200k nodes
// (measured in bench/solver/README.md), where IC's iterations grow like 1/h and a sparse
// Cholesky's work per node like the number of nodes (3D fill).
//
// Unknowns are aggregated node by node (`block` unknowns per node, numbered node-major as
// AssemblyPattern does), with one constant vector per component as near null space:
// the translations, which the mass term already makes the only slow modes of K.
// Smoother: Chebyshev polynomial in D^-1 A (symmetric, so the V-cycle is a valid CG
// preconditioner; made of matrix-vector products, so it runs on all threads and gives
// results independent of the thread count, unlike Gauss-Seidel).
#pragma once

#include "solver/linalg/sparse_pattern.hpp"

#include <Eigen/Dense>

#include <vector>

namespace slidewave::solver::linalg {

struct AmgSettings {
  int block = 1;                      // unknowns per node
  double strength_threshold = 0.08;   // |A_ab| > threshold sqrt(|A_aa| |A_bb|): strong
  int coarsest_unknowns = 800;        // dense Cholesky below this size
  int max_levels = 12;
  // A node without strong couplings forms a one-node aggregate (true) or is left out of the
  // coarse levels, its error to the smoother (false). Its row is then nearly diagonal (the
  // mass term dominates it: the water of K, whose viscosity is 1e-3 Pa s), so that Jacobi's
  // smoothing solves it; kept, such nodes made the coarse level of the Vajont medium's K 70k
  // of 135k unknowns (operator complexity 5.5, 2 levels), left out 5.4k (1.13, 3 levels),
  // CG iterations the same (48-50 to 1e-5): a V-cycle 0.41 -> 0.06 s (bench/solver/README.md).
  // true for H (as validated), false for K (AmgCg, block > 1).
  bool aggregate_isolated = true;
  int smoother_degree = 2;            // Chebyshev degree of pre- and post-smoothing
  double smoother_range = 20.0;       // smooths eigenvalues in [lambda_max / range, lambda_max]
};

class SmoothedAggregationAmg {
 public:
  // Builds the hierarchy for `matrix` (values and pattern); O(nnz) work. The V-cycle
  // reads `matrix` on the finest level: it must outlive the calls to apply().
  void setup(const SparseMatrix& matrix, const AmgSettings& settings);
  // The finest level's operator becomes `matrix` (same pattern, new values) and the
  // coarse levels are kept: the hierarchy of a nearby matrix still preconditions well.
  void update_finest(const SparseMatrix& matrix);
  // z = one V-cycle applied to r (z's previous contents are ignored).
  void apply(const Vector& r, Vector& z) const;

  // Frees the levels (setup() must follow before apply()); the dense factor of the coarsest
  // level is small and stays until the next setup().
  void clear() { levels_ = {}; }

  int level_count() const { return static_cast<int>(levels_.size()); }
  // Unknowns of level `i` (0: the finest).
  Eigen::Index level_rows(int i) const { return op(levels_[static_cast<std::size_t>(i)]).rows(); }
  // Sum of the nonzeros of all level matrices over those of the finest one.
  double operator_complexity() const;

 private:
  struct Level {
    const SparseMatrix* A = nullptr;  // the caller's matrix on the finest level, else `coarse`
    SparseMatrix coarse;
    SparseMatrix P, R;     // prolongation to this level from the next, R = P^T
    Vector inverse_diagonal;
    double lambda_max = 1.0;  // of D^-1 A
    mutable Vector x, b, r, d, z;
  };
  static const SparseMatrix& op(const Level& level);
  static void prepare_smoother(Level& level);
  void cycle(int level, const Vector& b, Vector& x) const;
  void smooth(const Level& level, const Vector& b, Vector& x, bool zero_guess, int degree) const;

  AmgSettings settings_;
  std::vector<Level> levels_;
  bool dense_coarsest_ = false;  // else the coarsest level is only smoothed (stalled coarsening)
  Eigen::LDLT<Eigen::MatrixXd> coarsest_;
};

}  // namespace slidewave::solver::linalg
