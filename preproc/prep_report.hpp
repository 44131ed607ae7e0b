// build/prep_report.json and its terminal summary: what a user checks before a long run
// (volumes, element counts and quality, elevation error, CRS, AOI). No time taken: the
// report is deterministic (the same inputs give the same bytes); prep prints the time.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "formats/case_config.hpp"
#include "preproc/mesh_statistics.hpp"

namespace slidewave::preproc {

nlohmann::ordered_json statistics_json(const MeshStatistics& stats);
nlohmann::ordered_json lab_report_json(const formats::CaseConfig& config, const MeshStatistics& stats);

// A few aligned lines for the terminal, from the report (lab or terrain).
std::string report_summary(const nlohmann::ordered_json& report);

}  // namespace slidewave::preproc
