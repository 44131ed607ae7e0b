// Assembly pattern and linear solvers: all backends solve the same SPD system, and the
// assembly is bitwise independent of the thread count; the direct solver's reused factor.
#include "solver/linalg/linear_solver.hpp"
#include "solver/linalg/sparse_pattern.hpp"
#include "solver/linalg/thread_limit.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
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

TEST(AssemblyPattern, ScatterIsSymmetricAndIndependentOfThreadsAndInElementOrder) {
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
  // Bitwise the sums of a serial scatter in element order (the order the gather keeps).
  SparseMatrix serial = pattern.make_matrix();
  const auto values = element_values(pattern, 1);
  const int m = pattern.element_matrix_size(), block = pattern.block();
  for (std::size_t e = 0; e < problem.elements.size(); ++e)
    for (int r = 0; r < m; ++r)
      for (int c = r; c < m; ++c) {
        const double value = values[e * static_cast<std::size_t>(pattern.element_upper_size()) + upper_index(m, r, c)];
        const int row = problem.elements[e][r / block] * block + r % block;
        const int col = problem.elements[e][c / block] * block + c % block;
        serial.coeffRef(row, col) += value;
        if (r != c) serial.coeffRef(col, row) += value;
      }
  for (int k = 0; k < A1.nonZeros(); ++k) ASSERT_EQ(A2.valuePtr()[k], serial.valuePtr()[k]);
  // Vectors: the same order.
  std::vector<double> element_vector(problem.elements.size() * static_cast<std::size_t>(m));
  for (std::size_t k = 0; k < element_vector.size(); ++k) element_vector[k] = std::sin(0.37 * static_cast<double>(k));
  Vector gathered;
  pattern2.scatter(element_vector, gathered);
  Vector summed = Vector::Zero(pattern.rows());
  for (std::size_t e = 0; e < problem.elements.size(); ++e)
    for (int r = 0; r < m; ++r)
      summed[problem.elements[e][r / block] * block + r % block] += element_vector[e * static_cast<std::size_t>(m) + static_cast<std::size_t>(r)];
  for (int k = 0; k < pattern.rows(); ++k) ASSERT_EQ(gathered[k], summed[k]);
  const SparseMatrix transpose = A1.transpose();
  EXPECT_NEAR((A1 - transpose).norm(), 0.0, 1e-14);
  // Row sums of the Laplacian part vanish; what is left is the 0.1 diagonal per element.
  EXPECT_GT(A1.diagonal().minCoeff(), 0.0);
}

// gather_strips (values computed by the caller, row strip by row strip) sums as scatter()
// does, in element order: with the stored values read through slot(), bitwise scatter's matrix
// on any thread count. The values span 8 decades, so that another order of the sums changes
// the bits; sum_over_elements is the serial element loop's sums, bitwise.
TEST(AssemblyPattern, GatherStripsIsBitwiseTheScatterOfTheSameValues) {
  auto problem = grid(16);
  std::shuffle(problem.elements.begin(), problem.elements.end(), std::mt19937(7));  // slots other than the elements
  constexpr int block = 2, m = 3 * block;
  AssemblyPattern<3> pattern;
  pattern.build(problem.n_nodes, block, problem.elements, static_cast<int>(problem.elements.size()));
  const int packed = pattern.element_upper_size();
  std::vector<double> values(problem.elements.size() * static_cast<std::size_t>(packed));
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = std::sin(0.37 * static_cast<double>(k)) * std::pow(10.0, static_cast<double>(k % 9));
  const SparseMatrix reference = [&] {
    SparseMatrix A = pattern.make_matrix();
    pattern.scatter(values, A);
    return A;
  }();
  auto strip = [&](int s, int la, double* out) {
    const double* ke = values.data() + static_cast<std::size_t>(s) * packed;
    for (int i = 0; i < block; ++i)
      for (int c = 0; c < m; ++c) {
        const int r = la * block + i;
        out[i * m + c] = ke[r <= c ? upper_index(m, r, c) : upper_index(m, c, r)];
      }
  };
  std::vector<double> per_element(problem.elements.size());
  for (std::size_t e = 0; e < per_element.size(); ++e) per_element[e] = std::cos(1.3 * static_cast<double>(e)) * std::pow(10.0, static_cast<double>(e % 7));
  std::vector<double> serial(static_cast<std::size_t>(problem.n_nodes), 0.0), per_slot(per_element.size());
  for (std::size_t e = 0; e < per_element.size(); ++e) {
    for (auto node : problem.elements[e]) serial[static_cast<std::size_t>(node)] += per_element[e];
    per_slot[static_cast<std::size_t>(pattern.slot(static_cast<int>(e)))] = per_element[e];
  }
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    SparseMatrix A = pattern.make_matrix();
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 1.0);  // overwritten, not added to
    pattern.gather_strips<block>(A, strip);
    ASSERT_EQ(A.nonZeros(), reference.nonZeros());
    for (int k = 0; k < A.nonZeros(); ++k) ASSERT_EQ(A.valuePtr()[k], reference.valuePtr()[k]) << threads << " threads, entry " << k;
    Vector sums;
    pattern.sum_over_elements(per_slot, sums);
    for (int a = 0; a < problem.n_nodes; ++a) ASSERT_EQ(sums[a], serial[static_cast<std::size_t>(a)]) << threads << " threads, node " << a;
  }
  omp_set_num_threads(1);
  SparseMatrix other_block = pattern.make_matrix();
  EXPECT_THROW(pattern.gather_strips<1>(other_block, [](int, int, double* out) { std::fill(out, out + 3, 0.0); }), std::logic_error);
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

// "auto" takes CHOLMOD below automatic_amg_min_rows unknowns and AMG-CG from there, chosen
// again for each pattern (analyze), and both solve to the tolerance.
TEST(LinearSolvers, AutoChoosesByTheSizeOfEachPattern) {
  SolverSettings settings;
  settings.kind = solver_kind_from_name("auto");
  settings.tolerance = 1e-10;
  auto solver = make_linear_solver(settings);
  for (int n : {20, 150, 20}) {  // 441 and 22801 unknowns, then small again
    const auto problem = grid(n);
    AssemblyPattern<3> pattern;
    pattern.build(problem.n_nodes, 1, problem.elements);
    auto A = pattern.make_matrix();
    pattern.scatter(element_values(pattern, 3), A);
    const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
    solver->analyze(A);
    solver->factorize(A);
    Vector x = Vector::Zero(A.rows());
    ASSERT_TRUE(solver->solve(b, x).success) << solver->name();
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-9) << solver->name();
    EXPECT_EQ(solver->name(), A.rows() < automatic_amg_min_rows ? "auto (cholmod)" : "auto (cg_amg)") << A.rows();
  }
}

// The direct solver keeping its factor across matrices of one pattern (reuse_factorization):
// every solve must still reach the tolerance, whether CG on the old factor serves (a
// nearby matrix), is exact at once (a multiple of the factored matrix), or gives up and
// refactorizes (a matrix far from the factor).
TEST(LinearSolvers, CholmodReusedFactorSolvesNewMatrices) {
  const auto problem = grid(20);
  AssemblyPattern<3> pattern;
  pattern.build(problem.n_nodes, 1, problem.elements);
  auto A = pattern.make_matrix();
  pattern.scatter(element_values(pattern, 5), A);
  const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
  SolverSettings settings;
  settings.kind = SolverKind::cholmod;
  settings.tolerance = 1e-10;
  settings.reuse_factorization = true;
  auto solver = make_linear_solver(settings);
  solver->analyze(A);
  solver->factorize(A);
  Vector x = Vector::Zero(A.rows());
  ASSERT_TRUE(solver->solve(b, x).success);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-12);  // fresh factor: direct

  auto check = [&](const SparseMatrix& M, const char* what) {
    solver->factorize(M);
    Vector y = Vector::Zero(M.rows());
    const auto stats = solver->solve(b, y);
    EXPECT_TRUE(stats.success) << what;
    EXPECT_LT((M * y - b).norm() / b.norm(), 1e-10) << what;
    return stats.iterations;
  };
  SparseMatrix doubled = 2.0 * A;
  EXPECT_EQ(check(doubled, "2 A"), 1);  // the factor of A preconditions 2 A exactly
  // A nearby matrix (each element's values changed by up to 5%): a few CG iterations.
  SparseMatrix nearby = pattern.make_matrix();
  auto values = element_values(pattern, 5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> change(0.95, 1.05);
  const int packed = pattern.element_upper_size();
  for (std::size_t e = 0; e < values.size() / static_cast<std::size_t>(packed); ++e) {
    const double factor = change(rng);
    for (int k = 0; k < packed; ++k) values[e * static_cast<std::size_t>(packed) + static_cast<std::size_t>(k)] *= factor;
  }
  pattern.scatter(values, nearby);
  const int nearby_iterations = check(nearby, "nearby");
  EXPECT_GT(nearby_iterations, 1);
  EXPECT_LE(nearby_iterations, 10);
  // Far from the factor of A (the diagonal scaled by 1 to 1000 across the grid): CG on it
  // does not reach 1e-10 in its iteration limit; the solve refactorizes.
  SparseMatrix far = A;
  for (int r = 0; r < far.rows(); ++r) far.coeffRef(r, r) *= std::pow(1000.0, static_cast<double>(r) / far.rows());
  solver->analyze(A);
  solver->factorize(A);
  EXPECT_GT(check(far, "far"), 10);  // CG's 10 iterations on the old factor, then the direct solve
  Vector direct = Vector::Zero(A.rows());
  auto fresh = make_linear_solver(SolverSettings{SolverKind::cholmod});
  fresh->analyze(far);
  fresh->factorize(far);
  fresh->solve(b, direct);
  Vector reused = Vector::Zero(A.rows());
  solver->factorize(far);  // the backend now factorizes every time on this pattern
  EXPECT_EQ(solver->solve(b, reused).iterations, 1);
  EXPECT_LT((reused - direct).norm() / direct.norm(), 1e-12);
}

// Random tetrahedra (4 distinct nodes each) over n_nodes nodes.
std::vector<std::array<std::int32_t, 4>> random_tetrahedra(int n_nodes, std::size_t count, std::mt19937& random) {
  std::vector<std::array<std::int32_t, 4>> elements;
  std::uniform_int_distribution<int> node(0, n_nodes - 1);
  while (elements.size() < count) {
    std::array<std::int32_t, 4> e{node(random), node(random), node(random), node(random)};
    std::array<std::int32_t, 4> sorted = e;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) elements.push_back(e);
  }
  return elements;
}

// The momentum assembly gathers element matrices a range of elements at a time
// (two_step_scheme.cpp, for memory): ranges in element order give bitwise the values of
// one scatter over all elements, whatever the range boundaries.
TEST(AssemblyPattern, ScatterByRangesIsBitwiseTheWholeScatter) {
  constexpr int npe = 4, block = 3;
  const int n_nodes = 40;
  std::mt19937 random(7);
  const auto elements = random_tetrahedra(n_nodes, 150, random);
  AssemblyPattern<npe> pattern;
  pattern.build(n_nodes, block, elements);
  const int packed = pattern.element_upper_size();
  std::vector<double> values(elements.size() * static_cast<std::size_t>(packed));
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (double& v : values) v = value(random) * std::pow(10.0, 6.0 * value(random));
  SparseMatrix whole = pattern.make_matrix(), ranges = pattern.make_matrix();
  pattern.scatter(values, whole);
  const int ne = static_cast<int>(elements.size());
  for (int first = 0; first < ne; first += 37)
    pattern.scatter(values.data() + static_cast<std::size_t>(first) * packed, first, std::min(ne, first + 37), ranges);
  ASSERT_EQ(whole.nonZeros(), ranges.nonZeros());
  EXPECT_GT(whole.norm(), 0.0);
  for (int k = 0; k < whole.nonZeros(); ++k) EXPECT_EQ(whole.valuePtr()[k], ranges.valuePtr()[k]) << "entry " << k;
}

// The gather has loops of its own for the blocks the scheme uses (1: H, 3: K in 3D) and a
// generic one (sparse_pattern.cpp): each gives bitwise the sums of a serial scatter in
// element order (values over 12 orders of magnitude, so that another order of the
// additions would show), on 1 and 2 threads.
TEST(AssemblyPattern, GatherOfEveryBlockIsTheSerialSumInElementOrder) {
  constexpr int npe = 4;
  const int n_nodes = 60;
  std::mt19937 random(11);
  const auto elements = random_tetrahedra(n_nodes, 300, random);
  for (int block : {1, 2, 3}) {
    AssemblyPattern<npe> pattern;
    pattern.build(n_nodes, block, elements);
    const int m = pattern.element_matrix_size(), packed = pattern.element_upper_size();
    std::vector<double> values(elements.size() * static_cast<std::size_t>(packed));
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    for (double& v : values) v = value(random) * std::pow(10.0, 6.0 * value(random));
    SparseMatrix serial = pattern.make_matrix();
    for (std::size_t e = 0; e < elements.size(); ++e)
      for (int r = 0; r < m; ++r)
        for (int c = r; c < m; ++c) {
          const double v = values[e * static_cast<std::size_t>(packed) + static_cast<std::size_t>(upper_index(m, r, c))];
          const int row = elements[e][r / block] * block + r % block;
          const int col = elements[e][c / block] * block + c % block;
          serial.coeffRef(row, col) += v;
          if (r != c) serial.coeffRef(col, row) += v;
        }
    ASSERT_EQ(serial.nonZeros(), pattern.make_matrix().nonZeros()) << "block " << block;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      SparseMatrix gathered = pattern.make_matrix();
      pattern.scatter(values, gathered);
      int different = 0;
      for (int k = 0; k < gathered.nonZeros(); ++k) different += gathered.valuePtr()[k] != serial.valuePtr()[k];
      EXPECT_EQ(different, 0) << "block " << block << ", " << threads << " threads";
    }
    EXPECT_GT(serial.norm(), 0.0);
  }
}

// Element values stored by slot (build's storage range: each range's elements by their
// smallest node) give bitwise the matrices and vectors of the storage in element order, the
// ranges of the momentum assembly included; the slots of each range are a permutation of it.
TEST(AssemblyPattern, SortedStorageIsBitwiseTheElementOrderStorage) {
  constexpr int npe = 4, block = 3, range = 64;
  const int n_nodes = 80;
  std::mt19937 random(5);
  const auto elements = random_tetrahedra(n_nodes, 300, random);
  const int ne = static_cast<int>(elements.size());
  AssemblyPattern<npe> plain, sorted;
  plain.build(n_nodes, block, elements);
  sorted.build(n_nodes, block, elements, range);
  const int packed = plain.element_upper_size(), m = plain.element_matrix_size();
  int moved = 0;
  for (int first = 0; first < ne; first += range) {
    std::vector<int> slots;
    for (int e = first; e < std::min(ne, first + range); ++e) {
      slots.push_back(sorted.slot(e));
      EXPECT_EQ(sorted.element_at(sorted.slot(e)), e);
      moved += sorted.slot(e) != e;
    }
    std::sort(slots.begin(), slots.end());
    for (std::size_t k = 0; k < slots.size(); ++k) ASSERT_EQ(slots[k], first + static_cast<int>(k));
  }
  EXPECT_GT(moved, ne / 2);  // random elements: most move
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<double> values(static_cast<std::size_t>(ne) * packed), by_slot(values.size());
  std::vector<double> vector_values(static_cast<std::size_t>(ne) * m), vector_by_slot(vector_values.size());
  for (double& v : values) v = value(random) * std::pow(10.0, 6.0 * value(random));
  for (double& v : vector_values) v = value(random) * std::pow(10.0, 6.0 * value(random));
  for (int e = 0; e < ne; ++e) {
    std::copy_n(values.begin() + std::ptrdiff_t(e) * packed, packed, by_slot.begin() + std::ptrdiff_t(sorted.slot(e)) * packed);
    std::copy_n(vector_values.begin() + std::ptrdiff_t(e) * m, m, vector_by_slot.begin() + std::ptrdiff_t(sorted.slot(e)) * m);
  }
  SparseMatrix reference = plain.make_matrix(), whole = sorted.make_matrix(), ranges = sorted.make_matrix();
  plain.scatter(values, reference);
  sorted.scatter(by_slot, whole);
  for (int first = 0; first < ne; first += range)
    sorted.scatter(by_slot.data() + static_cast<std::size_t>(first) * packed, first, std::min(ne, first + range), ranges);
  ASSERT_EQ(reference.nonZeros(), whole.nonZeros());
  for (int k = 0; k < reference.nonZeros(); ++k) {
    ASSERT_EQ(reference.valuePtr()[k], whole.valuePtr()[k]) << "entry " << k;
    ASSERT_EQ(reference.valuePtr()[k], ranges.valuePtr()[k]) << "entry " << k;
  }
  Vector plain_vector, sorted_vector;
  plain.scatter(vector_values, plain_vector);
  sorted.scatter(vector_by_slot, sorted_vector);
  for (int k = 0; k < plain.rows(); ++k) ASSERT_EQ(plain_vector[k], sorted_vector[k]) << "row " << k;
  // The pattern of the same elements with another block keeps the slots.
  AssemblyPattern<npe> scalar;
  scalar.build(sorted, 1);
  for (int e = 0; e < ne; ++e) ASSERT_EQ(scalar.slot(e), sorted.slot(e));
  // A range that is not a storage range is refused (its values would be read from other slots).
  EXPECT_THROW(sorted.scatter(by_slot.data(), 0, range / 2, ranges), std::logic_error);
}

// with_caller_thread_limit keeps a region that asks for more threads (as CHOLMOD's do)
// within the caller's count.
TEST(ThreadLimit, RegionsInsideGetAtMostTheCallersThreads) {
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    int team = 0;
    with_caller_thread_limit([&] {
#pragma omp parallel num_threads(4)
      {
#pragma omp single
        team = omp_get_num_threads();
      }
    });
    EXPECT_GE(team, 1);
    EXPECT_LE(team, threads);
  }
}

// with_thread_limit(1) on a 2-thread caller: the regions inside run on one thread, and
// omp_get_max_threads() says 1 there (OpenBLAS sizes its work split by it: a split for 2
// run by one thread waits on itself); the caller's count is back afterwards.
TEST(ThreadLimit, OneThreadLimitIsSeenInsideAndUndoneAfter) {
  omp_set_num_threads(2);
  int team = 0, max_inside = 0;
  with_thread_limit(1, [&] {
    max_inside = omp_get_max_threads();
#pragma omp parallel num_threads(4)
    {
#pragma omp single
      team = omp_get_num_threads();
    }
  });
  EXPECT_EQ(team, 1);
  EXPECT_EQ(max_inside, 1);
  EXPECT_EQ(omp_get_max_threads(), 2);
}

}  // namespace
}  // namespace slidewave::solver::linalg
