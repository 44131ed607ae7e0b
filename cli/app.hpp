// The command-line front end: option parsing, logging set-up, dispatch to the subcommands and
// the mapping of failures to exit codes (DESIGN.md): 0 ok, 1 runtime or numerical failure,
// 2 usage error, 3 invalid case or input data.
#pragma once

#include <filesystem>

namespace slidewave::cli {

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int failure = 1;
inline constexpr int usage = 2;
inline constexpr int invalid_input = 3;
}  // namespace exit_code

int run_command_line(int argc, char** argv);

// `slidewave validate`: load_case + check_inputs, every problem reported.
int cmd_validate(const std::filesystem::path& case_file, bool quiet);

// `slidewave info`: a summary of a file, as text or JSON.
int cmd_info(const std::filesystem::path& file, bool json);

}  // namespace slidewave::cli
