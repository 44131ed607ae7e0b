// cli::run_command_line is a function, not a process: a test or a library caller may run
// several command lines in one process. Each sets up its own logger; the second used to
// fail with spdlog's "logger with name 'slidewave' already exists".
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/app.hpp"

namespace {

int run(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "slidewave");
  std::vector<char*> argv;
  for (auto& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  return slidewave::cli::run_command_line(static_cast<int>(arguments.size()), argv.data());
}

TEST(CommandLine, RunsSeveralTimesInOneProcess) {
  const std::string good = std::string(SLIDEWAVE_CLI_TEST_DIR) + "/good_cases/nested/deeper/case.toml";
  const std::string bad = std::string(SLIDEWAVE_CLI_TEST_DIR) + "/bad_cases/negative_density.toml";
  EXPECT_EQ(run({"-q", "validate", good}), 0);
  EXPECT_EQ(run({"-v", "validate", good}), 0) << "a second command line, another log level";
  EXPECT_EQ(run({"validate", bad}), 3) << "and the exit codes still follow the input";
  EXPECT_EQ(run({"validate", good}), 0);
}

}  // namespace
