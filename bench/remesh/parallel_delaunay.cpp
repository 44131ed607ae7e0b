// Is CGAL's parallel 3D Delaunay insertion (Parallel_tag, TBB) usable for the remesher?
// It must be deterministic (same points -> same elements in the same order, DESIGN.md) and
// gain enough on this 2-core machine to pay for making it so. For each size: sequential
// and 2-thread builds (CPU and wall time), whether two parallel builds give the same cells
// in the same order, and the same set of cells (then a sort would restore determinism).
//   parallel_delaunay 200000
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "point_clouds.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::int32_t, K>;
using SequentialTds = CGAL::Triangulation_data_structure_3<Vb, CGAL::Delaunay_triangulation_cell_base_3<K>, CGAL::Sequential_tag>;
using ParallelTds = CGAL::Triangulation_data_structure_3<Vb, CGAL::Delaunay_triangulation_cell_base_3<K>, CGAL::Parallel_tag>;
using Sequential = CGAL::Delaunay_triangulation_3<K, SequentialTds>;
using Parallel = CGAL::Delaunay_triangulation_3<K, ParallelTds>;
using Points = std::vector<std::pair<K::Point_3, std::int32_t>>;
using Cells = std::vector<std::array<std::int32_t, 4>>;

template <typename T>
Cells cells_of(const T& t) {
  Cells cells;
  for (auto c : t.finite_cell_handles()) cells.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  return cells;
}

Cells canonical(Cells cells) {
  for (auto& c : cells) std::sort(c.begin(), c.end());
  std::sort(cells.begin(), cells.end());
  return cells;
}

struct Times {
  double wall, cpu;
};

template <typename F>
Times timed(F&& f) {
  const auto w0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  f();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(),
          static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200'000;
  const auto mesh = slidewave::bench::water_block(n);
  Points points;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const auto& x = mesh.nodes.x[i];
    points.emplace_back(K::Point_3(x[0], x[1], x[2]), static_cast<std::int32_t>(i));
  }
  Cells sequential_cells, parallel_a, parallel_b;
  const Times seq = timed([&] {
    Sequential t(points.begin(), points.end());
    sequential_cells = cells_of(t);
  });
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const CGAL::Bbox_3 box(-0.1, -0.1, -0.1, 1.1, 1.1, 1.1);
  Times par{};
  for (Cells* out : {&parallel_a, &parallel_b}) {
    par = timed([&] {
      Parallel::Lock_data_structure locking(box, 50);
      Parallel t(points.begin(), points.end(), &locking);
      *out = cells_of(t);
    });
  }
  const Times sort = timed([&] { (void)canonical(parallel_a); });
  std::printf("nodes %zu cells %zu | sequential wall %.3f s cpu %.3f s | 2 threads wall %.3f s cpu %.3f s | speed-up (wall) %.2f\n",
              points.size(), sequential_cells.size(), seq.wall, seq.cpu, par.wall, par.cpu, seq.wall / par.wall);
  std::printf("two parallel builds: same order %s, same cells %s, same cells as sequential %s; canonical sort %.3f s\n",
              parallel_a == parallel_b ? "yes" : "NO", canonical(parallel_a) == canonical(parallel_b) ? "yes" : "NO",
              canonical(parallel_a) == canonical(sequential_cells) ? "yes" : "NO", sort.wall);
  return 0;
}
