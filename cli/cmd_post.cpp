// slidewave post: run/ -> out/ (maps, runup line, sections, probes, plots); the work is in
// postproc/post.cpp. Bad input (formats::InputError) reaches main() and gives exit 3 before
// anything is written; a failure while writing gives exit 1 and leaves no partial file.
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"
#include "postproc/post.hpp"

namespace slidewave::cli {

int cmd_post(const formats::CaseConfig& config, const GlobalOptions& options) {
  postproc::PostOptions post_options;
  post_options.overwrite = options.overwrite;
  const auto written = postproc::run_post(config, post_options);
  spdlog::info("post: {} files in {}", written.size(), (config.case_dir / "out").string());
  return 0;
}

}  // namespace slidewave::cli
