// slidewave run: first stub. The solver owners replace this body.
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"

namespace slidewave::cli {

int cmd_run(const formats::CaseConfig& /*config*/, const RunOptions& /*run_options*/,
            const GlobalOptions& /*options*/) {
  spdlog::error("run: not available in this version");
  return 1;
}

}  // namespace slidewave::cli
