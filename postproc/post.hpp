// slidewave post: run/ -> out/ (DESIGN.md, "Files between stages").
//   out/maps/*.tif          eta_max h_max speed_max arrival_time slide_h_max deposit_thickness bed_change
//   out/runup_line.geojson  inundated area and runup line (3D terrain cases)
//   out/maxima.nc           the maps as one CF grid
//   out/sections.nc, out/probes.nc (CF-1.8 timeSeries) and out/sections.csv, out/probes.csv
//   out/plots/*.png         hydrographs, gauge and probe series, maps on a hillshade
//   out/snapshot_sections.nc/.csv  sections of the case that the run did not monitor,
//                           computed from run/snapshots/ (at the snapshot times)
// Every file is written to a temporary name and renamed when complete.
#pragma once

#include <filesystem>
#include <vector>

#include "formats/case_config.hpp"

namespace slidewave::postproc {

struct PostOptions {
  bool overwrite = false;  // replace existing outputs (else: exit 3 naming them)
  bool plots = true;       // draw out/plots/*.png (needs python3 + matplotlib)
};

// Runs post for the case; returns the files written. Throws formats::InputError for bad
// input (missing run outputs, sections outside the domain, ...) before writing anything,
// std::runtime_error on a failure while writing.
std::vector<std::filesystem::path> run_post(const formats::CaseConfig& config, const PostOptions& options);

}  // namespace slidewave::postproc
