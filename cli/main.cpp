// slidewave: the command line of the toolchain (DESIGN.md, "CLI").
#include "cli/app.hpp"

int main(int argc, char** argv) { return slidewave::cli::run_command_line(argc, argv); }
