// The NetCDF-CF outputs of slidewave post, in the netCDF classic (64-bit offset) format:
// it carries everything CF-1.8 needs and, unlike netCDF-4, holds no library provenance that
// changes between builds, so identical runs give identical files.
//
//   sections.nc  CF-1.8 discrete sampling geometry, featureType timeSeries: one instance
//                per section, its polyline as a CF geometry (geometry_type line), the
//                water and slide discharges, areas and levels over time.
//   probes.nc    featureType timeSeries: one instance per probe or gauge at its position.
//   maxima.nc    the maps of out/maps/ as one CF grid (x, y in the DEM's CRS, grid_mapping).
// Time is in seconds since the release of the slide (t = 0 of the run).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/georef.hpp"
#include "postproc/series.hpp"
#include "solver/monitors/envelopes.hpp"

namespace slidewave::postproc {

// What the sign of a section discharge means, written with every discharge.
inline constexpr const char* kDischargeSign =
    "positive for flow crossing the section from the left to the right of its line, looking along the line from "
    "its first point to its last (2D: positive towards +x)";

struct SectionGeometry {
  std::string name;
  std::vector<std::array<double, 2>> line;  // CRS coordinates (local for lab cases)
};

struct ProbeLocation {
  std::string name;
  double x = 0.0, y = 0.0;
  std::optional<double> z;  // absent for surface gauges
};

void write_sections_nc(const std::filesystem::path& path, const Series& series,
                       const std::vector<SectionGeometry>& sections, const std::string& crs_wkt);
void write_probes_nc(const std::filesystem::path& path, const Series& series,
                     const std::vector<ProbeLocation>& probes, const std::string& crs_wkt);
void write_maxima_nc(const std::filesystem::path& path, const solver::monitors::EnvelopeMaps& maps,
                     const formats::Georef& georef);

}  // namespace slidewave::postproc
