// run/envelopes.h5: the map envelopes of a run on the output raster (local coordinates).
// Root attributes: west, north, cell_size, nx, ny (the OutputGrid), wet_threshold, last_time.
// Datasets (ny x nx float64, row 0 north, NaN where never set): bed, eta_max, h_max,
// speed_max, arrival_time, time_of_h_max, initial_h, slide_h_max, slide_h_initial,
// slide_h_final; each with `units` and `description` attributes. slidewave post turns them
// into the GeoTIFFs of out/maps/ (DESIGN.md).
#pragma once

#include <filesystem>

#include "solver/monitors/envelopes.hpp"

namespace slidewave::solver::monitors {

void write_envelopes(const std::filesystem::path& path, const EnvelopeMaps& maps);
EnvelopeMaps read_envelopes(const std::filesystem::path& path);

}  // namespace slidewave::solver::monitors
