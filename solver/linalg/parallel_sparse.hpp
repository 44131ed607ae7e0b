// Sparse-matrix operations of the AMG set-up on all OpenMP threads, bitwise equal to Eigen's
// serial ones (so the hierarchy, and every solve on it, does not depend on the thread count).
//
// Why they can be split: Eigen computes each row of a row-major sparse product (or sum, or
// diagonal scaling) from the same row of its left operand alone, in the same order (its
// conservative product accumulates row j of A*B over row j of A, entry by entry), so the
// rows of `first .. first + count` of the result are the result of the same expression on
// A.middleRows(first, count). A transpose copies values: its only freedom is the order of
// the entries within a row, which is by increasing column of the result (Eigen's too).
// Measured in bench/solver/README.md ("Session 8"): the Galerkin products of the AMG set-up
// were the largest serial item of the pressure solve.
#pragma once

#include "solver/linalg/sparse_pattern.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

namespace slidewave::solver::linalg {

// Rows below which the operations stay on one thread (a parallel region costs more).
inline constexpr Eigen::Index parallel_sparse_min_rows = 4096;

// The row-major matrix of `rows` x `cols` whose rows first .. first + count are
// rows_of(first, count) (a SparseMatrix of count rows), blocks computed on all threads and
// stacked in row order.
template <typename RowsOf>
SparseMatrix by_row_blocks(Eigen::Index rows, Eigen::Index cols, RowsOf&& rows_of) {
  const int blocks = rows < parallel_sparse_min_rows ? 1 : std::max(1, omp_get_max_threads());
  if (blocks == 1) {
    SparseMatrix whole = rows_of(Eigen::Index{0}, rows);
    whole.makeCompressed();
    return whole;
  }
  std::vector<SparseMatrix> part(static_cast<std::size_t>(blocks));
  std::vector<Eigen::Index> offset(static_cast<std::size_t>(blocks) + 1, 0);
  SparseMatrix result(rows, cols);
#pragma omp parallel
  {
#pragma omp for schedule(static, 1)
    for (int b = 0; b < blocks; ++b) {
      const Eigen::Index first = rows * b / blocks, last = rows * (b + 1) / blocks;
      part[static_cast<std::size_t>(b)] = rows_of(first, last - first);
      part[static_cast<std::size_t>(b)].makeCompressed();
    }
#pragma omp single
    {
      for (int b = 0; b < blocks; ++b) offset[static_cast<std::size_t>(b) + 1] = offset[static_cast<std::size_t>(b)] + part[static_cast<std::size_t>(b)].nonZeros();
      result.resizeNonZeros(offset.back());
    }
#pragma omp for schedule(static, 1)
    for (int b = 0; b < blocks; ++b) {
      const SparseMatrix& p = part[static_cast<std::size_t>(b)];
      const Eigen::Index first = rows * b / blocks, at = offset[static_cast<std::size_t>(b)];
      for (Eigen::Index r = 0; r < p.rows(); ++r) result.outerIndexPtr()[first + r + 1] = static_cast<int>(at + p.outerIndexPtr()[r + 1]);
      std::copy(p.innerIndexPtr(), p.innerIndexPtr() + p.nonZeros(), result.innerIndexPtr() + at);
      std::copy(p.valuePtr(), p.valuePtr() + p.nonZeros(), result.valuePtr() + at);
      SparseMatrix().swap(part[static_cast<std::size_t>(b)]);
    }
  }
  result.outerIndexPtr()[0] = 0;
  return result;
}

// Matrix-vector products of the solvers: y = A x (assign), y += A x (add), y -= A x
// (subtract), bitwise Eigen's y.noalias() = A * x, y += A * x, y -= A * x (every row summed
// in its storage order from 0, then y_i + alpha * sum with alpha = 1 or -1, as Eigen does).
// On all threads only from parallel_matvec_min_nonzeros: Eigen's own product opens a
// parallel region from 20 000 nonzeros, and with passive waits each region costs the wake of
// the other thread, about what a 2-thread split of a few 100 000 nonzeros saves (the AMG
// V-cycle at 11k 3D nodes: ~600 such regions per step, H slower on 2 threads than on 1;
// bench/solver/README.md, session 8).
inline constexpr Eigen::Index parallel_matvec_min_nonzeros = 250000;
enum class Accumulate { assign, add, subtract };
void multiply(const SparseMatrix& A, const Vector& x, Vector& y, Accumulate mode);

// A * B, bitwise Eigen's.
SparseMatrix parallel_product(const SparseMatrix& A, const SparseMatrix& B);

// A^T (row-major), bitwise Eigen's SparseMatrix(A.transpose()).
SparseMatrix parallel_transpose(const SparseMatrix& A);

}  // namespace slidewave::solver::linalg
