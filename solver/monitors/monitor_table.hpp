// run/monitors.h5 until the shared writer of solver/output lands: one row per time step,
// one named float64 column per quantity (1D dataset named by the column, with `units`),
// columns in creation order. Rows are kept in memory and the file is rewritten whole
// (atomically) at each flush, so a reader never sees a half-written file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace slidewave::solver::monitors {

struct Column {
  std::string name;   // e.g. "section.B.water_discharge"
  std::string units;  // UDUNITS spelling, e.g. "m3 s-1"
  std::string description;
};

class MonitorTable {
 public:
  MonitorTable() = default;
  explicit MonitorTable(std::vector<Column> columns);
  void add_columns(const std::vector<Column>& columns);
  void append_row(const std::vector<double>& row);  // one value per column, in order

  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<double>& values(std::size_t column) const { return values_[column]; }
  // The values of the column named `name`; throws std::out_of_range when there is none.
  const std::vector<double>& values(const std::string& name) const;
  std::size_t rows() const { return values_.empty() ? 0 : values_.front().size(); }

  void write(const std::filesystem::path& path) const;
  static MonitorTable read(const std::filesystem::path& path);

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<double>> values_;  // by column
};

}  // namespace slidewave::solver::monitors
