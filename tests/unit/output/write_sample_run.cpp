// Writes run2d/ and run3d/ (three snapshots each, meshes changing between them, and a
// monitors.h5) under the folder given, for tests that read them with other tools (ParaView).
#include <iomanip>
#include <iostream>

#include "sample_meshes.hpp"
#include "solver/monitors/monitor_table.hpp"
#include "solver/output/snapshot_series.hpp"

using namespace slidewave;

template <int Dim>
void write_run(const std::filesystem::path& dir, int n) {
  solver::output::SnapshotSeries series(dir);
  solver::monitors::MonitorTable monitors;
  monitors.add_column({"time", "s", "simulated time at the end of the step"});
  for (int k = 0; k < 3; ++k) {
    const auto mesh = test::sample_mesh<Dim>(n + k, 11u + static_cast<unsigned>(k), 0.1 * k);
    series.write<Dim>(mesh, 0.05 * k, 10 * k);
    monitors.append_row({0.05 * k});
    // What the ParaView test compares against: sizes and the range of velocity x.
    double vmax = 0.0;
    for (const auto& v : mesh.nodes.v) vmax = std::max(vmax, v[0]);
    std::cout << Dim << " " << 0.05 * k << " " << mesh.nodes.size() << " " << mesh.elements.size() << " " << vmax << "\n";
  }
  monitors.write(dir / "monitors.h5");
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_sample_run FOLDER\n";
    return 2;
  }
  const std::filesystem::path root = argv[1];
  std::filesystem::remove_all(root);
  std::cout << std::setprecision(17);
  write_run<2>(root / "run2d", 6);
  write_run<3>(root / "run3d", 4);
  return 0;
}
