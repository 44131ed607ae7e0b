// out/runup_line.geojson: where the water went. The runup line of the reference paper
// (Sec. 4.8, Fig. 22) is the envelope of the positions water reached at any step; on the
// output raster that is the outline of the cells ever wet (h_max > wet_threshold). The file
// holds, in the DEM's CRS:
//   kind = "inundated":  polygons of the land ever wetted above the initial lake (cells wet
//                        at some step but dry in the initial state), with their area and
//                        the highest water-surface elevation reached in them;
//   kind = "runup_line": the outline (exterior rings, as lines) of the area ever wetted,
//                        lake included: its landward parts are the runup limit.
#pragma once

#include <filesystem>

#include "formats/georef.hpp"
#include "solver/monitors/envelopes.hpp"

namespace slidewave::postproc {

void write_runup_geojson(const std::filesystem::path& path, const solver::monitors::EnvelopeMaps& maps,
                         const formats::Georef& georef);

}  // namespace slidewave::postproc
