// slidewave validate: the case file (formats::load_case) and then its input data
// (check_inputs, GDAL-based); every problem of either kind is reported, one per line.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "formats/case_file.hpp"
#include "formats/errors.hpp"

namespace slidewave::cli {

int cmd_validate(const std::filesystem::path& case_file, bool quiet) {
  std::vector<formats::Diagnostic> problems;
  try {
    const formats::CaseConfig config = formats::load_case(case_file);
    spdlog::info("{}: case file read ({} material{}, {} part{}); checking the input data", case_file.string(),
                 config.materials.size(), config.materials.size() == 1 ? "" : "s", config.parts.size(),
                 config.parts.size() == 1 ? "" : "s");
    spdlog::debug("case folder: {}", config.case_dir.string());
    // The data checks need a readable case: they run only when the case file itself is valid.
    problems = check_inputs(config);
  } catch (const formats::InputError& e) {
    problems = e.diagnostics();
  }
  for (const auto& problem : problems) spdlog::error("{}", problem.to_string());
  if (!problems.empty()) {
    spdlog::error("{}: {} problem{} found", case_file.string(), problems.size(), problems.size() == 1 ? "" : "s");
    return exit_code::invalid_input;
  }
  if (!quiet) fmt::print("{}: valid\n", case_file.string());
  return exit_code::ok;
}

}  // namespace slidewave::cli
