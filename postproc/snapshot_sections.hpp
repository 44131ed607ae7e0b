// Sections added after the run: `slidewave post` computes the hydrographs of the case's
// sections that run/monitors.h5 does not have from the snapshots of run/snapshots/ (the
// `fields` layout of docs/results-layout.md), with the same cut as the run monitors
// (solver/monitors/sections.hpp), at the snapshot times only -- so their time series is
// coarser than the monitors' every-step rows, and goes to its own files
// (out/snapshot_sections.nc, out/snapshot_sections.csv).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "postproc/series.hpp"
#include "solver/monitors/monitor_spec.hpp"

namespace slidewave::postproc {

// The snapshot files of a run folder, in step order.
std::vector<std::filesystem::path> list_snapshots(const std::filesystem::path& run_dir);

// Samples `sections` (local coordinates) on every snapshot; material roles by material
// name through `role_of_name`. Throws std::runtime_error naming a snapshot it cannot read.
Series sections_from_snapshots(const std::vector<std::filesystem::path>& snapshots,
                               const std::vector<solver::monitors::SectionSpec>& sections,
                               const std::function<solver::monitors::MaterialRole(const std::string&)>& role_of_name);

}  // namespace slidewave::postproc
