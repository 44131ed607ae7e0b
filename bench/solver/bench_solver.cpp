// bench_solver: time per PFEM step of a collapsing water column (the dam break's first
// steps, with remeshing every step), split into remesh / assembly / momentum solve /
// pressure solve, for a given dimension, node count, thread count and linear solvers.
//
//   bench_solver DIM NODES THREADS STEPS [momentum_solver] [pressure_solver]
//   e.g. bench_solver 3 50000 2 5 cg_jacobi cholmod
// BENCH_FACTORIZE_ONCE=1: factorize K once per step (SchemeSettings::refactorize_momentum_every_iteration).
// Solvers: cg_jacobi, cg_ic, cholmod. Prints one line of figures per step and a summary:
// seconds per step and per 1000 nodes, nodes per second, nonlinear and CG iterations.
// Compare configurations as ratios measured in one session (the machine is shared).
#include "column_meshes.hpp"
#include "solver/remesh/remesh.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace slidewave::solver;

template <int Dim>
int run(long target_nodes, int threads, int steps, const std::string& momentum, const std::string& pressure) {
  testing::ColumnSpec spec;
  spec.width = 0.5;
  spec.height = 1.0;
  spec.depth = 0.5;
  spec.right_wall = false;
  spec.tank_length = 2.0;
  spec.wall_height = 1.2;
  spec.wall_kind = NodeKind::rigid_noslip;
  // Node count of the column ~ (W/h)(H/h)[(D/h)] = target.
  const double volume = Dim == 2 ? spec.width * spec.height : spec.width * spec.height * spec.depth;
  spec.spacing = std::pow(volume / static_cast<double>(target_nodes), 1.0 / Dim);
  ParticleMesh<Dim> mesh;
  if constexpr (Dim == 2) mesh = testing::make_column_2d(spec);
  else mesh = testing::make_column_3d(spec);

  SchemeSettings<Dim> scheme;
  scheme.gravity[Dim - 1] = -9.81;
  scheme.momentum_solver.kind = linalg::solver_kind_from_name(momentum);
  scheme.pressure_solver.kind = linalg::solver_kind_from_name(pressure);
  scheme.momentum_solver.tolerance = scheme.pressure_solver.tolerance = 1e-8;
  // K may be solved loosely: the scheme recomputes its residual at every nonlinear
  // iteration, so an inexact velocity increment only costs iterations (measured here).
  if (const char* tolerance = std::getenv("BENCH_MOMENTUM_TOLERANCE")) scheme.momentum_solver.tolerance = std::atof(tolerance);
  scheme.momentum_solver.reuse_preconditioner = scheme.pressure_solver.reuse_preconditioner =
      std::getenv("BENCH_REUSE_PRECONDITIONER") != nullptr;
  scheme.refactorize_momentum_every_iteration = std::getenv("BENCH_FACTORIZE_ONCE") == nullptr;
  TimeSettings time;
  time.dt = 1.0e-3;
  time.end_time = 1.0;
  time.threads = threads;
  double remesh_seconds = 0.0;
  RemeshSettings remesh_settings;
  PfemSimulation<Dim> simulation(std::move(mesh), testing::water_table(), scheme, time,
                                 [&](ParticleMesh<Dim>& m) { remesh<Dim>(m, remesh_settings); });
  double total = 0.0, assembly = 0.0, msolve = 0.0, psolve = 0.0, remesh_total = 0.0;
  long iterations = 0, m_iterations = 0, p_iterations = 0;
  std::size_t nodes = 0;
  for (int s = 0; s < steps; ++s) {
    const auto start = std::chrono::steady_clock::now();
    const auto report = simulation.step();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("step %d: %zu nodes %zu elements, %.3f s (remesh %.3f assembly %.3f momentum %.3f pressure %.3f), "
                "%d iterations, solver iterations %d / %d, cut-backs %d\n",
                s + 1, report.node_count, report.element_count, seconds, report.remesh_seconds,
                report.scheme.assembly_seconds, report.scheme.momentum_solve_seconds,
                report.scheme.pressure_solve_seconds, report.scheme.iterations,
                report.scheme.momentum_solver_iterations, report.scheme.pressure_solver_iterations, report.cutbacks);
    if (s == 0) continue;  // the first step pays the allocation of everything
    total += seconds;
    remesh_total += report.remesh_seconds;
    assembly += report.scheme.assembly_seconds;
    msolve += report.scheme.momentum_solve_seconds;
    psolve += report.scheme.pressure_solve_seconds;
    iterations += report.scheme.iterations;
    m_iterations += report.scheme.momentum_solver_iterations;
    p_iterations += report.scheme.pressure_solver_iterations;
    nodes = report.node_count;
  }
  (void)remesh_seconds;
  const int n = std::max(steps - 1, 1);
  std::printf("SUMMARY dim %d nodes %zu threads %d solvers %s/%s: %.3f s/step (remesh %.3f, assembly %.3f, "
              "momentum %.3f, pressure %.3f, other %.3f: attempts cut back and bookkeeping), %.4f s per step per 1000 nodes, %.0f nodes/s, "
              "%.1f nonlinear iterations/step, %.1f / %.1f solver iterations per nonlinear iteration\n",
              Dim, nodes, threads, momentum.c_str(), pressure.c_str(), total / n, remesh_total / n, assembly / n,
              msolve / n, psolve / n, (total - remesh_total - assembly - msolve - psolve) / n,
              total / n / (static_cast<double>(nodes) / 1000.0), static_cast<double>(nodes) * n / total,
              static_cast<double>(iterations) / n, static_cast<double>(m_iterations) / std::max(iterations, 1L),
              static_cast<double>(p_iterations) / std::max(iterations, 1L));
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s DIM NODES THREADS STEPS [momentum_solver] [pressure_solver]\n", argv[0]);
    return 2;
  }
  const int dim = std::atoi(argv[1]);
  const long nodes = std::atol(argv[2]);
  const int threads = std::atoi(argv[3]);
  const int steps = std::atoi(argv[4]);
  const std::string momentum = argc > 5 ? argv[5] : "cholmod";
  const std::string pressure = argc > 6 ? argv[6] : "cholmod";
  return dim == 2 ? run<2>(nodes, threads, steps, momentum, pressure) : run<3>(nodes, threads, steps, momentum, pressure);
}
