#include "postproc/csv_series.hpp"

#include <fmt/format.h>

#include <cmath>

namespace slidewave::postproc {

std::string series_csv(const Series& series, const std::vector<std::string>& kinds) {
  std::vector<const Quantity*> columns;
  std::string out = "time_s";
  for (const auto& kind : kinds)
    for (const Station* s : series.of_kind(kind))
      for (const auto& q : s->quantities) {
        columns.push_back(&q);
        out += fmt::format(",{}.{} [{}]", s->name, q.name, q.units);
      }
  out += '\n';
  for (std::size_t t = 0; t < series.time.size(); ++t) {
    out += fmt::format("{}", series.time[t]);
    for (const Quantity* q : columns) {
      const double v = t < q->values.size() ? q->values[t] : NAN;
      out += std::isnan(v) ? std::string(",") : fmt::format(",{}", v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace slidewave::postproc
