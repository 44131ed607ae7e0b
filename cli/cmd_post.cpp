// slidewave post: first stub. The post-processing owner replaces this body.
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"

namespace slidewave::cli {

int cmd_post(const formats::CaseConfig& /*config*/, const GlobalOptions& /*options*/) {
  spdlog::error("post: not available in this version");
  return 1;
}

}  // namespace slidewave::cli
