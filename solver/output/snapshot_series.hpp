// The time series of snapshots of a run: run/snapshots/step_NNNNNN.h5 and the one XDMF 3
// index run/run.xdmf (a Temporal collection of one grid per snapshot) that ParaView opens
// as a time series. The index is rewritten, atomically, after each snapshot, so that it
// always lists complete files only and can be opened while the run goes on.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "solver/output/snapshot.hpp"

namespace slidewave::solver::output {

class SnapshotSeries {
 public:
  explicit SnapshotSeries(std::filesystem::path run_dir);

  // Writes snapshots/step_NNNNNN.h5, then the index.
  template <int Dim>
  const SnapshotInfo& write(const ParticleMesh<Dim>& mesh, double time, long step, SnapshotContent content = SnapshotContent::fields);

  // After a restart from step `last_step`: indexes the snapshots already written up to that
  // step (read back from their files) and deletes those after it, which the interrupted
  // run wrote past its last checkpoint and the restarted run will write again.
  void resume(long last_step);

  const std::vector<SnapshotInfo>& snapshots() const { return snapshots_; }
  std::filesystem::path xdmf_path() const { return run_dir_ / "run.xdmf"; }

 private:
  void write_index() const;
  std::filesystem::path run_dir_;
  std::vector<SnapshotInfo> snapshots_;
};

// The XDMF 3 text for these snapshots (paths relative to the run folder).
std::string xdmf_text(const std::vector<SnapshotInfo>& snapshots);

}  // namespace slidewave::solver::output
