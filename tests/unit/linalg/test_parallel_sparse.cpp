// The AMG set-up's parallel sparse operations against Eigen's serial ones, bitwise: the
// hierarchy (and so every pressure solve) must not depend on the thread count.
#include "solver/linalg/parallel_sparse.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace slidewave::solver::linalg;

namespace {

// A random sparse matrix with `per_row` entries per row on average, some rows empty,
// values of mixed signs and magnitudes (so that a changed summation order shows).
SparseMatrix random_matrix(int rows, int cols, int per_row, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<int> column(0, cols - 1), entries(0, 2 * per_row);
  std::uniform_real_distribution<double> value(-1.0, 1.0), exponent(-6.0, 6.0);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int r = 0; r < rows; ++r) {
    const int n = r % 97 == 0 ? 0 : entries(generator);
    for (int k = 0; k < n; ++k) triplets.emplace_back(r, column(generator), value(generator) * std::pow(10.0, exponent(generator)));
  }
  SparseMatrix A(rows, cols);
  A.setFromTriplets(triplets.begin(), triplets.end());
  return A;
}

bool bitwise_equal(const SparseMatrix& a, const SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  SparseMatrix x = a, y = b;
  x.makeCompressed();
  y.makeCompressed();
  const auto nnz = static_cast<std::size_t>(x.nonZeros());
  return std::memcmp(x.outerIndexPtr(), y.outerIndexPtr(), sizeof(int) * static_cast<std::size_t>(x.rows() + 1)) == 0 &&
         std::memcmp(x.innerIndexPtr(), y.innerIndexPtr(), sizeof(int) * nnz) == 0 &&
         std::memcmp(x.valuePtr(), y.valuePtr(), sizeof(double) * nnz) == 0;
}

class ParallelSparse : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    saved_ = omp_get_max_threads();
    omp_set_num_threads(GetParam());
  }
  void TearDown() override { omp_set_num_threads(saved_); }
  int saved_ = 1;
};

TEST_P(ParallelSparse, ProductIsBitwiseEigens) {
  const SparseMatrix A = random_matrix(9000, 7000, 12, 1), B = random_matrix(7000, 5000, 9, 2);
  ASSERT_GE(A.rows(), parallel_sparse_min_rows);  // the parallel path
  const SparseMatrix serial = A * B;
  EXPECT_TRUE(bitwise_equal(parallel_product(A, B), serial));
  // A product of sums of many terms: any other summation order would change low bits.
  const SparseMatrix AAt = A * SparseMatrix(A.transpose());
  EXPECT_TRUE(bitwise_equal(parallel_product(A, SparseMatrix(A.transpose())), AAt));
}

TEST_P(ParallelSparse, TransposeIsBitwiseEigens) {
  const SparseMatrix A = random_matrix(9000, 3000, 10, 3);
  EXPECT_TRUE(bitwise_equal(parallel_transpose(A), SparseMatrix(A.transpose())));
  SparseMatrix uncompressed = A;
  uncompressed.coeffRef(17, 5) += 1.0;  // may leave the storage uncompressed
  EXPECT_TRUE(bitwise_equal(parallel_transpose(uncompressed), SparseMatrix(uncompressed.transpose())));
}

TEST_P(ParallelSparse, RowBlocksOfADifferenceAreTheWholeDifference) {
  const SparseMatrix A = random_matrix(9000, 4000, 8, 4), B = random_matrix(9000, 4000, 8, 5);
  const Vector d = Vector::LinSpaced(9000, -2.0, 3.0);
  const SparseMatrix whole = A - SparseMatrix(d.asDiagonal() * B);
  const SparseMatrix blocks = by_row_blocks(A.rows(), A.cols(), [&](Eigen::Index first, Eigen::Index count) -> SparseMatrix {
    return A.middleRows(first, count) - SparseMatrix(d.segment(first, count).asDiagonal() * B.middleRows(first, count));
  });
  EXPECT_TRUE(bitwise_equal(blocks, whole));
}

TEST(ParallelSparseCheck, ComparisonSeesALastBitChange) {
  // The check above must be able to fail: one ulp in one value is a difference.
  const SparseMatrix A = random_matrix(5000, 5000, 5, 6);
  SparseMatrix B = A;
  B.valuePtr()[B.nonZeros() / 2] = std::nextafter(B.valuePtr()[B.nonZeros() / 2], 10.0);
  EXPECT_TRUE(bitwise_equal(A, A));
  EXPECT_FALSE(bitwise_equal(A, B));
}

INSTANTIATE_TEST_SUITE_P(Threads, ParallelSparse, ::testing::Values(1, 2, 3));

}  // namespace
