// bench_amg: the AMG-CG pressure solve alone, set-up (factorize) and solve, on a 3D
// Laplacian plus mass (the shape of the scheme's H) of N^3 unknowns, per thread count.
//   bench_amg N THREADS REPETITIONS      e.g. OMP_WAIT_POLICY=PASSIVE bench_amg 38 2 10
// Prints the means of main-thread CPU, process CPU and wall seconds of set-up and solve,
// and a checksum of the solution (bitwise comparisons across builds and thread counts).
// On a loaded machine compare the main thread's CPU: with passive waits it is the work a
// step's critical path does (the serial parts plus the main thread's share of the loops).
#include "solver/linalg/linear_solver.hpp"

#include <omp.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

using namespace slidewave::solver::linalg;

namespace {

double clock_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1.0e-9 * static_cast<double>(t.tv_nsec);
}

struct Times {
  double main = 0, process = 0, wall = 0;
};

template <typename F>
Times timed(F&& f) {
  const double m = clock_seconds(CLOCK_THREAD_CPUTIME_ID), p = clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
  const auto w = std::chrono::steady_clock::now();
  f();
  return {clock_seconds(CLOCK_THREAD_CPUTIME_ID) - m, clock_seconds(CLOCK_PROCESS_CPUTIME_ID) - p,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w).count()};
}

// 7-point Laplacian with a mass term and slightly varying coefficients (SPD).
SparseMatrix pressure_like(int n) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = id(i, j, k);
        double diagonal = 1e-3;
        const int offsets[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& o : offsets) {
          const int ii = i + o[0], jj = j + o[1], kk = k + o[2];
          if (ii >= n || jj >= n || kk >= n) continue;
          const double c = 1.0 + 0.3 * std::sin(0.1 * a);
          const int b = id(ii, jj, kk);
          t.emplace_back(a, b, -c);
          t.emplace_back(b, a, -c);
          diagonal += c;
          t.emplace_back(b, b, c);
        }
        t.emplace_back(a, a, diagonal);
      }
  SparseMatrix A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 38;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const int repetitions = argc > 3 ? std::atoi(argv[3]) : 5;
  omp_set_num_threads(threads);
  const SparseMatrix A = pressure_like(n);
  Vector b(A.rows());
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * static_cast<double>(i)) + 0.5;
  SolverSettings settings;
  settings.kind = SolverKind::cg_amg;
  settings.tolerance = 1e-6;
  settings.reuse_preconditioner = false;
  auto solver = make_linear_solver(settings);
  solver->analyze(A);
  Times setup, solve;
  int iterations = 0;
  std::uint64_t checksum = 0;
  for (int r = 0; r < repetitions; ++r) {
    const Times s = timed([&] { solver->factorize(A); });
    Vector x = Vector::Zero(A.rows());
    SolveStats stats;
    const Times v = timed([&] { stats = solver->solve(b, x); });
    setup.main += s.main, setup.process += s.process, setup.wall += s.wall;
    solve.main += v.main, solve.process += v.process, solve.wall += v.wall;
    iterations = stats.iterations;
    checksum = 0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &x[i], sizeof bits);
      checksum = checksum * 1099511628211ULL ^ bits;
    }
  }
  const double k = 1.0 / repetitions;
  std::printf("bench_amg n %d unknowns %ld nnz %ld threads %d: set-up main %.4f process %.4f wall %.4f s | solve (%d it.) main %.4f process %.4f wall %.4f s | checksum %016llx\n",
              n, static_cast<long>(A.rows()), static_cast<long>(A.nonZeros()), threads, setup.main * k, setup.process * k, setup.wall * k,
              iterations, solve.main * k, solve.process * k, solve.wall * k, static_cast<unsigned long long>(checksum));
  return 0;
}
