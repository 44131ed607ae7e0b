// Remesh cost against a bare CGAL Delaunay of the same points, measured in the same run
// (issue 3: remesh at most 2x the bare Delaunay). Sizes: 10k, 50k, 200k nodes in 3D, and
// 10k in 2D. Three variants per size:
//   BareDelaunay   only the CGAL triangulation (spatially sorted insertion), the reference;
//   RemeshFilter   Delaunay + alpha/rigid filter + elements, boundary, flags (no node changes);
//   RemeshFull     the same with node removal/insertion, on a cloud that needs some of it
//                  (as after a flow step: 1% of the nodes moved next to a neighbour).
// The ratio to report is RemeshX / BareDelaunay at the same size, in CPU time (the machine
// is shared: wall time measures the other processes too); `per_node_us` is CPU
// microseconds per node.
#include <benchmark/benchmark.h>

#include <random>

#include "point_clouds.hpp"
#include "solver/remesh/remesh.hpp"

namespace {

using namespace slidewave;

solver::ParticleMesh<3> cloud(std::size_t n) { return bench::water_block(n); }

// A cloud after a flow step: meshed once (the previous step's mesh), then 1% of the water
// nodes pushed to 0.2 h from a neighbour (removal), and the upper half of the water lifted
// by 0.4 h, which stretches the layer of elements at mid-height (insertion).
solver::ParticleMesh<3> disturbed_cloud(std::size_t n) {
  auto mesh = bench::water_block(n);
  solver::remesh(mesh, solver::RemeshSettings{});
  auto& x = mesh.nodes.x;
  const auto& kind = mesh.nodes.kind;
  for (std::size_t i = 1; i < mesh.nodes.size(); i += 100)
    if (kind[i] == solver::NodeKind::fluid && kind[i - 1] == solver::NodeKind::fluid && !mesh.nodes.free_surface[i]) {
      x[i] = x[i - 1];
      x[i][2] += 0.2 * mesh.nodes.h[i];
    }
  // Stretch a thin slab around z = 0.5 vertically: its elements grow.
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (kind[i] == solver::NodeKind::fluid && x[i][2] > 0.5) x[i][2] += 0.4 * mesh.nodes.h[i];
  return mesh;
}

void per_node(benchmark::State& state, std::size_t nodes) {
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["per_node_us"] = benchmark::Counter(static_cast<double>(nodes) * 1e-6,
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BareDelaunay3D(benchmark::State& state) {
  const auto mesh = cloud(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(solver::bare_delaunay<3>(mesh.nodes));
  per_node(state, mesh.nodes.size());
}

void RemeshFilter3D(benchmark::State& state) {
  const auto original = cloud(static_cast<std::size_t>(state.range(0)));
  solver::RemeshSettings settings;
  settings.manage_nodes = false;
  for (auto _ : state) {
    state.PauseTiming();
    auto mesh = original;
    state.ResumeTiming();
    benchmark::DoNotOptimize(solver::remesh(mesh, settings).elements);
  }
  per_node(state, original.nodes.size());
}

void RemeshFull3D(benchmark::State& state) {
  const auto original = disturbed_cloud(static_cast<std::size_t>(state.range(0)));
  solver::RemeshStats stats;
  for (auto _ : state) {
    state.PauseTiming();
    auto mesh = original;
    state.ResumeTiming();
    stats = solver::remesh(mesh, solver::RemeshSettings{});
  }
  per_node(state, original.nodes.size());
  state.counters["removed"] = static_cast<double>(stats.nodes_removed);
  state.counters["inserted"] = static_cast<double>(stats.nodes_inserted);
}

solver::ParticleMesh<2> cloud2d(std::size_t n) {
  solver::ParticleMesh<2> mesh;
  mesh.material_names = {"water"};
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  const double h = 1.0 / side;
  std::mt19937 random(1);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  auto& nodes = mesh.nodes;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const bool rigid = j == 0 || i == 0 || i == side - 1;
      solver::NodeValues<2> node;
      node.x = {i * h + (rigid ? 0.0 : jitter(random)), j * h + (rigid ? 0.0 : jitter(random))};
      node.normal = j == 0 ? solver::Vec<2>{0, -1} : i == 0 ? solver::Vec<2>{-1, 0} : i == side - 1 ? solver::Vec<2>{1, 0} : solver::Vec<2>{};
      node.kind = rigid ? solver::NodeKind::rigid_noslip : solver::NodeKind::fluid;
      node.group = rigid ? solver::BoundaryGroup::wall : solver::BoundaryGroup::none;
      node.material = rigid ? -1 : 0;
      node.h = h;
      nodes.push_back(node);
    }
  return mesh;
}

void BareDelaunay2D(benchmark::State& state) {
  const auto mesh = cloud2d(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(solver::bare_delaunay<2>(mesh.nodes));
  per_node(state, mesh.nodes.size());
}

void RemeshFull2D(benchmark::State& state) {
  const auto original = cloud2d(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    auto mesh = original;
    state.ResumeTiming();
    benchmark::DoNotOptimize(solver::remesh(mesh, solver::RemeshSettings{}).elements);
  }
  per_node(state, original.nodes.size());
}

}  // namespace

BENCHMARK(BareDelaunay3D)->Arg(10'000)->Arg(50'000)->Arg(200'000)->Arg(729'000)->Unit(benchmark::kMillisecond);
BENCHMARK(RemeshFilter3D)->Arg(10'000)->Arg(50'000)->Arg(200'000)->Unit(benchmark::kMillisecond);
BENCHMARK(RemeshFull3D)->Arg(10'000)->Arg(50'000)->Arg(200'000)->Arg(729'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BareDelaunay2D)->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK(RemeshFull2D)->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
