// The time series of run/monitors.h5 regrouped by what they describe: one station per
// section, probe and gauge, each with its quantities (column names `KIND.NAME.QUANTITY`).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/monitors/monitor_table.hpp"

namespace slidewave::postproc {

struct Quantity {
  std::string name;   // e.g. water_discharge
  std::string units;
  std::string description;
  std::vector<double> values;  // one per time
};

struct Station {
  std::string kind;  // section, probe, gauge
  std::string name;
  std::vector<Quantity> quantities;
  const Quantity* find(const std::string& quantity) const;
};

struct Series {
  std::vector<double> time;       // s since release
  std::vector<Station> stations;  // in column order
  std::vector<const Station*> of_kind(const std::string& kind) const;
};

// Throws std::runtime_error when the table has no `time` column.
Series group_series(const solver::monitors::MonitorTable& table);

}  // namespace slidewave::postproc
