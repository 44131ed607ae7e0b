// The PNG plots of out/plots/, drawn by postproc/plot_outputs.py with Debian's matplotlib
// (a well-kept plotting library rather than drawing by hand). The script's text is built
// into the executable; it runs under the first Python that has matplotlib, numpy and GDAL:
// $SLIDEWAVE_PYTHON, then python3 on PATH, then the system /usr/bin/python3.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace slidewave::postproc {

// The Python interpreter to plot with, or nothing (with `why` saying what is missing).
std::optional<std::string> find_plot_python(std::string& why);

// Runs the plot script on `out_dir`; throws std::runtime_error when it fails.
void draw_plots(const std::string& python, const std::filesystem::path& out_dir,
                const std::optional<std::filesystem::path>& dem);

}  // namespace slidewave::postproc
