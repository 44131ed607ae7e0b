// CSV copies of the time series for spreadsheets: one row per time step, a `time_s` column
// then `NAME.quantity [units]` columns; empty cells where a value is undefined (a dry gauge,
// a probe in air). Numbers in the shortest form that reads back exactly.
#pragma once

#include <string>
#include <vector>

#include "postproc/series.hpp"

namespace slidewave::postproc {

std::string series_csv(const Series& series, const std::vector<std::string>& kinds);

}  // namespace slidewave::postproc
