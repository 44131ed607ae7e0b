// Peak memory of one 3D remesh per node (issue 3: at most 10 kB per node). Run one size
// per process, since the peak resident size (getrusage ru_maxrss) only grows:
//   remesh_memory 200000
// prints nodes, elements, the resident size before remeshing (the node arrays), the peak
// after two remeshes (the second as in every later step, with the previous mesh held),
// and the peak per node in bytes.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>

#include "point_clouds.hpp"
#include "solver/remesh/remesh.hpp"

namespace {
double peak_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;  // kB on Linux
}
}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200'000;
  auto mesh = slidewave::bench::water_block(n);
  const double before = peak_bytes();
  slidewave::solver::remesh(mesh, slidewave::solver::RemeshSettings{});
  // The second remesh is the one of every later step: the previous mesh is still held
  // (node management reads it) while the new triangulation is built.
  const auto stats = slidewave::solver::remesh(mesh, slidewave::solver::RemeshSettings{});
  const double after = peak_bytes();
  std::printf("nodes %zu elements %zu rss_before_MB %.1f peak_MB %.1f peak_per_node_B %.0f remesh_only_per_node_B %.0f\n",
              mesh.nodes.size(), stats.elements, before / 1e6, after / 1e6, after / static_cast<double>(mesh.nodes.size()),
              (after - before) / static_cast<double>(mesh.nodes.size()));
  return 0;
}
