#include "solver/monitors/monitor_table.hpp"

#include <stdexcept>

#include "solver/monitors/hdf5_io.hpp"

namespace slidewave::solver::monitors {

MonitorTable::MonitorTable(std::vector<Column> columns) { add_columns(columns); }

void MonitorTable::add_columns(const std::vector<Column>& columns) {
  if (rows() > 0) throw std::logic_error("monitor columns must all be declared before the first row");
  for (const auto& c : columns) {
    for (const auto& existing : columns_)
      if (existing.name == c.name) throw std::invalid_argument("monitor column '" + c.name + "' declared twice");
    columns_.push_back(c);
    values_.emplace_back();
  }
}

void MonitorTable::append_row(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::invalid_argument("monitor row has " + std::to_string(row.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  for (std::size_t c = 0; c < row.size(); ++c) values_[c].push_back(row[c]);
}

const std::vector<double>& MonitorTable::values(const std::string& name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].name == name) return values_[c];
  throw std::out_of_range("monitors have no column '" + name + "'");
}

void MonitorTable::write(const std::filesystem::path& path) const {
  h5::File file;
  file.attributes = {{"rows", static_cast<double>(rows())}};
  for (std::size_t c = 0; c < columns_.size(); ++c)
    file.datasets.push_back({columns_[c].name, {values_[c].size()}, values_[c], columns_[c].units,
                             columns_[c].description});
  h5::write(path, file);
}

MonitorTable MonitorTable::read(const std::filesystem::path& path) {
  const h5::File file = h5::read(path);
  MonitorTable table;
  for (const auto& d : file.datasets) {
    if (d.shape.size() != 1) continue;
    table.columns_.push_back({d.name, d.units, d.description});
    table.values_.push_back(d.values);
  }
  return table;
}

}  // namespace slidewave::solver::monitors
