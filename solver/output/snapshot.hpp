// Snapshots of the PFEM state: run/snapshots/step_NNNNNN.h5, one HDF5 file per output time,
// each with its own nodes and connectivity (the mesh changes every step), indexed by one
// run/run.xdmf that ParaView opens as a time series. Layout: docs/results-layout.md.
//
// Two contents: `fields` (what ParaView shows: coordinates, connectivity, velocity,
// pressure, materials, node kind, free-surface and isolated flags) and `full` (every array
// of Nodes, the mesh and the boundary: a state a run can restart from, bit for bit, used by
// the checkpoint). Both are written atomically (temporary name, rename when complete) and
// deterministically (same state, same bytes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver::output {

enum class SnapshotContent { fields, full };

// What the XDMF index needs to know about one snapshot file.
struct SnapshotInfo {
  std::filesystem::path file;  // relative to the run folder: snapshots/step_000123.h5
  long step = 0;
  double time = 0.0;
  int dimension = 0;
  std::size_t nodes = 0;
  std::size_t elements = 0;
  std::vector<std::string> material_names;
};

// "snapshots/step_000123.h5" (six digits at least, more when the step needs them).
std::filesystem::path snapshot_name(long step);

// Writes the snapshot to `path` atomically (an existing file is replaced).
template <int Dim>
SnapshotInfo write_snapshot(const std::filesystem::path& path, const ParticleMesh<Dim>& mesh, double time, long step,
                            SnapshotContent content = SnapshotContent::fields);

// Reads a `full` snapshot back into a mesh equal, array for array, to the one written.
// Throws formats::InputError naming the file if it is not a full snapshot of dimension Dim.
template <int Dim>
ParticleMesh<Dim> read_snapshot(const std::filesystem::path& path, double& time, long& step);

// Time, step, sizes and materials of any snapshot, from its attributes and dataset shapes.
SnapshotInfo read_snapshot_info(const std::filesystem::path& path);

}  // namespace slidewave::solver::output
