// slidewave prep: first stub. The preprocessing owner replaces these bodies.
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"

namespace slidewave::cli {

int cmd_prep(const formats::CaseConfig& /*config*/, const GlobalOptions& /*options*/) {
  spdlog::error("prep: not available in this version");
  return 1;
}

std::vector<formats::Diagnostic> check_inputs(const formats::CaseConfig& /*config*/) {
  return {};
}

}  // namespace slidewave::cli
