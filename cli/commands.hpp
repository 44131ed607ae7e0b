// The subcommands of the slidewave executable and the options they share.
// This header is a contract: cli/cmd_prep.cpp, cli/cmd_run.cpp and cli/cmd_post.cpp are
// filled in by the stage owners against these signatures. Every command returns the
// process exit code of DESIGN.md (0 ok, 1 runtime or numerical failure, 3 invalid input);
// bad input may also be reported by throwing formats::InputError, which main() turns into 3.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "formats/atomic_file.hpp"
#include "formats/case_config.hpp"
#include "formats/errors.hpp"

namespace slidewave::cli {

enum class ProgressMode { automatic, always, never };

// Options every subcommand accepts (-v/-q, --log-level, --progress, --overwrite).
struct GlobalOptions {
  ProgressMode progress = ProgressMode::automatic;
  bool overwrite = false;  // allow replacing existing outputs (formats::atomic_write)
};

// What --overwrite means for formats::atomic_write and formats::check_writable.
inline formats::Overwrite overwrite_policy(const GlobalOptions& options) {
  return options.overwrite ? formats::Overwrite::allow : formats::Overwrite::forbid;
}

// Options of `slidewave run` only.
struct RunOptions {
  bool restart = false;             // continue from run/checkpoint.h5
  std::optional<double> end_time;   // s; overrides [solver] end_time
  std::optional<int> threads;       // overrides [solver] threads (0: all cores)
};

// case.toml -> build/ (mesh.msh, georef.json, prep_report.json).
int cmd_prep(const formats::CaseConfig& config, const GlobalOptions& options);
// build/ -> run/ (snapshots, monitors, envelopes, checkpoint).
int cmd_run(const formats::CaseConfig& config, const RunOptions& run_options, const GlobalOptions& options);
// run/ -> out/ (maps, runup line, sections, probes, plots).
int cmd_post(const formats::CaseConfig& config, const GlobalOptions& options);

// Checks of the input data that need GDAL/OGR (CRS, coverage of the AOI, nodata, reservoir
// level inside the DEM range, ...). Run by `validate` and at the start of `prep`; returns
// every problem found (empty: all good). Implemented in cli/cmd_prep.cpp.
std::vector<formats::Diagnostic> check_inputs(const formats::CaseConfig& config);

}  // namespace slidewave::cli
