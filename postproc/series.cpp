#include "postproc/series.hpp"

#include <stdexcept>

namespace slidewave::postproc {

const Quantity* Station::find(const std::string& quantity) const {
  for (const auto& q : quantities)
    if (q.name == quantity) return &q;
  return nullptr;
}

std::vector<const Station*> Series::of_kind(const std::string& kind) const {
  std::vector<const Station*> out;
  for (const auto& s : stations)
    if (s.kind == kind) out.push_back(&s);
  return out;
}

Series group_series(const solver::monitors::MonitorTable& table) {
  Series series;
  series.time = table.values("time");
  for (std::size_t c = 0; c < table.columns().size(); ++c) {
    const auto& column = table.columns()[c];
    const auto first = column.name.find('.');
    const auto last = column.name.rfind('.');
    if (first == std::string::npos || last == first) continue;  // time, dt, volumes...: not a station
    const std::string kind = column.name.substr(0, first);
    if (kind != "section" && kind != "probe" && kind != "gauge") continue;
    const std::string name = column.name.substr(first + 1, last - first - 1);
    Station* station = nullptr;
    for (auto& s : series.stations)
      if (s.kind == kind && s.name == name) station = &s;
    if (!station) station = &series.stations.emplace_back(Station{kind, name, {}});
    station->quantities.push_back({column.name.substr(last + 1), column.units, column.description, table.values(c)});
  }
  return series;
}

}  // namespace slidewave::postproc
