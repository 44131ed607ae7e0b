#include "solver/monitors/monitor_table.hpp"

#include <stdexcept>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"
#include "solver/output/hdf5_file.hpp"

namespace slidewave::solver::monitors {

namespace {
constexpr const char* format_name = "slidewave monitors";
// 1024 rows (8 kB) per chunk: small enough for short runs, few chunks for long ones.
constexpr std::size_t chunk_rows = 1024;
}  // namespace

MonitorTable::MonitorTable(std::vector<Column> columns) { add_columns(columns); }

std::size_t MonitorTable::add_column(const Column& column) {
  if (rows_ > 0) throw std::logic_error("monitor columns must all be declared before the first row");
  if (column.name.empty() || column.name.find('/') != std::string::npos)
    throw std::invalid_argument("monitor column name must be non-empty and without '/': '" + column.name + "'");
  for (const auto& existing : columns_)
    if (existing.name == column.name) throw std::invalid_argument("monitor column '" + column.name + "' declared twice");
  columns_.push_back(column);
  values_.emplace_back();
  return columns_.size() - 1;
}

void MonitorTable::add_columns(const std::vector<Column>& columns) {
  for (const auto& c : columns) add_column(c);
}

void MonitorTable::append_row(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::invalid_argument("monitor row has " + std::to_string(row.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  for (std::size_t c = 0; c < row.size(); ++c) values_[c].push_back(row[c]);
  ++rows_;
}

void MonitorTable::truncate(std::size_t rows) {
  if (rows > rows_)
    throw std::invalid_argument("monitors: cannot truncate " + std::to_string(rows_) + " rows to " + std::to_string(rows));
  for (auto& v : values_) v.resize(rows);
  rows_ = rows;
}

std::size_t MonitorTable::column_index(const std::string& name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].name == name) return c;
  throw std::out_of_range("monitors have no column '" + name + "'");
}

const std::vector<double>& MonitorTable::values(const std::string& name) const { return values_[column_index(name)]; }

void MonitorTable::write(const std::filesystem::path& path) const {
  formats::atomic_write(path, formats::Overwrite::allow, [&](const std::filesystem::path& temporary) {
    output::h5::Writer w(temporary);
    w.attribute("/", "format", std::string(format_name));
    w.attribute("/", "rows", static_cast<std::int64_t>(rows_));
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      w.write_extendible(columns_[c].name, values_[c], chunk_rows);
      w.attribute(columns_[c].name, "units", columns_[c].units);
      w.attribute(columns_[c].name, "description", columns_[c].description);
    }
    w.close();
  });
}

MonitorTable MonitorTable::read(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& message) {
    throw formats::InputError(formats::Diagnostic{path, 0, "", message});
  };
  if (!std::filesystem::exists(path)) fail("monitor file not found");
  MonitorTable table;
  try {
    output::h5::Reader r(path);
    if (r.text_attribute("/", "format") != format_name) fail("not a slidewave monitor file (no format attribute)");
    const auto rows = static_cast<std::size_t>(r.int_attribute("/", "rows"));
    for (const auto& name : r.links("/")) {
      if (r.shape(name).size() != 1) continue;
      table.columns_.push_back({name, r.text_attribute(name, "units"), r.text_attribute(name, "description")});
      table.values_.push_back(r.doubles(name));
      if (table.values_.back().size() != rows)
        fail("column '" + name + "' has " + std::to_string(table.values_.back().size()) + " rows, the file says " +
             std::to_string(rows) + " (truncated?)");
    }
    table.rows_ = rows;
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(std::string("unreadable monitor file: ") + e.what());
  }
  return table;
}

}  // namespace slidewave::solver::monitors
