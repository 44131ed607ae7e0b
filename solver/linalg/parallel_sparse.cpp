#include "solver/linalg/parallel_sparse.hpp"

namespace slidewave::solver::linalg {

namespace {

double row_times(const SparseMatrix& A, const Vector& x, Eigen::Index row) {
  double sum = 0.0;
  for (SparseMatrix::InnerIterator it(A, row); it; ++it) sum += it.value() * x[it.index()];
  return sum;
}

template <Accumulate Mode>
void multiply_rows(const SparseMatrix& A, const Vector& x, Vector& y) {
  const auto rows = static_cast<int>(A.rows());
  const double alpha = Mode == Accumulate::subtract ? -1.0 : 1.0;
  if (Mode == Accumulate::assign) y.setZero(rows);
  // Chunks of rows taken on demand (as Eigen's): a thread that a loaded machine runs late
  // takes fewer of them; the sums are per row, so the split does not change the result.
  const int chunk = std::max(1, rows / (4 * std::max(1, omp_get_max_threads())));
#pragma omp parallel for schedule(dynamic, chunk) if (A.nonZeros() >= parallel_matvec_min_nonzeros)
  for (int i = 0; i < rows; ++i) y[i] += alpha * row_times(A, x, i);
}

}  // namespace

void multiply(const SparseMatrix& A, const Vector& x, Vector& y, Accumulate mode) {
  switch (mode) {
    case Accumulate::assign: return multiply_rows<Accumulate::assign>(A, x, y);
    case Accumulate::add: return multiply_rows<Accumulate::add>(A, x, y);
    case Accumulate::subtract: return multiply_rows<Accumulate::subtract>(A, x, y);
  }
}

SparseMatrix parallel_product(const SparseMatrix& A, const SparseMatrix& B) {
  return by_row_blocks(A.rows(), B.cols(), [&](Eigen::Index first, Eigen::Index count) -> SparseMatrix {
    if (first == 0 && count == A.rows()) return A * B;
    return A.middleRows(first, count) * B;
  });
}

// Two passes over row blocks of A: the entries of each block per column (a row of the
// result), then each block writes its entries after those of the blocks above it, so every
// row of the result holds its entries by increasing row of A, as Eigen's serial transpose.
SparseMatrix parallel_transpose(const SparseMatrix& A) {
  const Eigen::Index rows = A.rows(), cols = A.cols();
  if (rows < parallel_sparse_min_rows) return SparseMatrix(A.transpose());
  if (!A.isCompressed()) {
    SparseMatrix compressed = A;
    compressed.makeCompressed();
    return parallel_transpose(compressed);
  }
  const int blocks = std::max(1, omp_get_max_threads());
  const auto width = static_cast<std::size_t>(cols);
  std::vector<int> count(static_cast<std::size_t>(blocks) * width, 0);
  SparseMatrix result(cols, rows);
  result.resizeNonZeros(A.nonZeros());
  int* start = result.outerIndexPtr();
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* value = A.valuePtr();
  const auto block_rows = [&](int b) {
    return std::pair<Eigen::Index, Eigen::Index>{rows * b / blocks, rows * (b + 1) / blocks};
  };
#pragma omp parallel
  {
#pragma omp for schedule(static, 1)
    for (int b = 0; b < blocks; ++b) {
      int* mine = count.data() + static_cast<std::size_t>(b) * width;
      const auto [first, last] = block_rows(b);
      for (Eigen::Index r = first; r < last; ++r)
        for (int k = outer[r]; k < outer[r + 1]; ++k) ++mine[inner[k]];
    }
#pragma omp single
    {
      // count[b][c] becomes where block b's first entry of result row c goes.
      int next = 0;
      for (std::size_t c = 0; c < width; ++c) {
        start[c] = next;
        for (int b = 0; b < blocks; ++b) {
          int& slot = count[static_cast<std::size_t>(b) * width + c];
          const int here = slot;
          slot = next;
          next += here;
        }
      }
      start[width] = next;
    }
#pragma omp for schedule(static, 1)
    for (int b = 0; b < blocks; ++b) {
      int* position = count.data() + static_cast<std::size_t>(b) * width;
      const auto [first, last] = block_rows(b);
      for (Eigen::Index r = first; r < last; ++r)
        for (int k = outer[r]; k < outer[r + 1]; ++k) {
          const int at = position[inner[k]]++;
          result.innerIndexPtr()[at] = static_cast<int>(r);
          result.valuePtr()[at] = value[k];
        }
    }
  }
  return result;
}

}  // namespace slidewave::solver::linalg
