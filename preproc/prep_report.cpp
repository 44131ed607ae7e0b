#include "preproc/prep_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace slidewave::preproc {
namespace {

// Reports keep a fixed number of significant digits so that they read well and diff well.
double rounded(double value, int digits = 6) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(value)))));
  return std::round(value * scale) / scale;
}

const char* measure_unit(int dimension) { return dimension == 3 ? "m3" : dimension == 2 ? "m2" : "m"; }

}  // namespace

nlohmann::ordered_json statistics_json(const MeshStatistics& stats) {
  nlohmann::ordered_json groups = nlohmann::ordered_json::array();
  for (const auto& g : stats.groups) {
    groups.push_back({{"name", g.name},
                      {"dimension", g.dimension},
                      {"elements", g.elements},
                      {"measure", rounded(g.measure)},
                      {"measure_unit", measure_unit(g.dimension)},
                      {"min_quality", rounded(g.min_quality, 3)},
                      {"mean_quality", rounded(g.mean_quality, 3)},
                      {"elements_below_quality_0.1", g.poor_elements}});
  }
  return {{"nodes", stats.nodes}, {"physical_groups", groups}};
}

nlohmann::ordered_json lab_report_json(const formats::CaseConfig& config, const MeshStatistics& stats) {
  nlohmann::ordered_json report;
  report["case"] = config.info.name;
  report["kind"] = "geometry";
  report["geo"] = config.geometry->geo.filename().string();
  report["dimension"] = config.geometry->dimension;
  report["mesh"] = statistics_json(stats);
  return report;
}

std::string report_summary(const nlohmann::ordered_json& report) {
  std::string s;
  if (report.contains("crs")) s += fmt::format("CRS            {}\n", report["crs"]["name"].get<std::string>());
  if (report.contains("aoi")) {
    const auto& a = report["aoi"];
    s += fmt::format("AOI            [{}, {}, {}, {}]\n", a[0].get<double>(), a[1].get<double>(), a[2].get<double>(),
                     a[3].get<double>());
  }
  if (report.contains("volumes")) {
    for (const auto& [part, v] : report["volumes"].items())
      s += fmt::format("{:<14} mesh {:.6g} m3, rasters {:.6g} m3 ({:+.3f} %)\n", part + " volume",
                       v["mesh"].get<double>(), v["raster"].get<double>(), v["relative_difference_percent"].get<double>());
  }
  if (report.contains("elevation_error")) {
    const auto& e = report["elevation_error"];
    s += fmt::format("mesh vs DEM    RMS {:.3g} m, max {:.3g} m\n", e["rms"].get<double>(), e["max"].get<double>());
  }
  const auto& mesh = report["mesh"];
  s += fmt::format("nodes          {}\n", mesh["nodes"].get<std::size_t>());
  for (const auto& g : mesh["physical_groups"])
    s += fmt::format("{:<14} {:>9} elements  {:.6g} {}  quality min {:.3f} mean {:.3f}\n", g["name"].get<std::string>(),
                     g["elements"].get<std::size_t>(), g["measure"].get<double>(), g["measure_unit"].get<std::string>(),
                     g["min_quality"].get<double>(), g["mean_quality"].get<double>());
  return s;
}

}  // namespace slidewave::preproc
