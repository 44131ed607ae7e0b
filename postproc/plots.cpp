#include "postproc/plots.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "plot_script.hpp"

namespace slidewave::postproc {

namespace {

// Runs argv (no shell: paths need no quoting); returns the exit status, -1 if it could not start.
int run_program(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (quiet) {
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
      }
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::optional<std::string> find_plot_python(std::string& why) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SLIDEWAVE_PYTHON"); env && *env) candidates.emplace_back(env);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  bool any_python = false;
  for (const auto& python : candidates) {
    if (run_program({python, "-c", "pass"}, true) != 0) continue;
    any_python = true;
    if (run_program({python, "-c", "import matplotlib, numpy; from osgeo import gdal"}, true) == 0) return python;
  }
  why = any_python ? "python3 has no matplotlib, numpy or GDAL bindings: install the Debian packages "
                     "python3-matplotlib python3-numpy python3-gdal (scripts/setup does), or point "
                     "SLIDEWAVE_PYTHON at a Python that has them"
                   : "python3 is missing: install the Debian packages python3 python3-matplotlib python3-numpy "
                     "python3-gdal (scripts/setup does), or set SLIDEWAVE_PYTHON";
  return std::nullopt;
}

void draw_plots(const std::string& python, const std::filesystem::path& out_dir,
                const std::optional<std::filesystem::path>& dem) {
  // The script goes next to the plots under a hidden name, and is removed afterwards.
  std::filesystem::create_directories(out_dir / "plots");
  const std::filesystem::path script = out_dir / "plots" / ".plot_outputs.py";
  {
    std::ofstream file(script);
    file << kPlotScript;
    if (!file) throw std::runtime_error("cannot write " + script.string());
  }
  std::vector<std::string> argv{python, script.string(), out_dir.string()};
  if (dem) {
    argv.push_back("--dem");
    argv.push_back(dem->string());
  }
  const int status = run_program(argv, false);
  std::error_code ignored;
  std::filesystem::remove(script, ignored);
  if (status != 0)
    throw std::runtime_error("plots: " + python + " postproc/plot_outputs.py failed (exit " + std::to_string(status) + ")");
}

}  // namespace slidewave::postproc
