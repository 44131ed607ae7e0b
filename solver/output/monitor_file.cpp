#include "solver/output/monitor_file.hpp"

#include <cmath>
#include <stdexcept>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"
#include "solver/output/hdf5_file.hpp"

namespace slidewave::solver::output {

namespace {
constexpr const char* format_name = "slidewave monitors";
constexpr double unset = std::numeric_limits<double>::quiet_NaN();
// 1024 rows (8 kB) per chunk: small enough for short runs, few chunks for long ones.
constexpr std::size_t chunk_rows = 1024;
}  // namespace

MonitorFile::MonitorFile(std::filesystem::path path) : path_(std::move(path)) {}

std::size_t MonitorFile::add_column(const MonitorColumn& column) {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == column.name) return i;
  if (column.name.empty() || column.name.find('/') != std::string::npos)
    throw std::invalid_argument("monitor column name must be non-empty and without '/': '" + column.name + "'");
  columns_.push_back(column);
  values_.emplace_back(rows_, unset);
  pending_.push_back(unset);
  return columns_.size() - 1;
}

std::size_t MonitorFile::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return i;
  throw std::out_of_range("monitors: no column named '" + name + "'");
}

void MonitorFile::set(std::size_t column, double value) { pending_.at(column) = value; }

void MonitorFile::end_row() {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    values_[c].push_back(pending_[c]);
    pending_[c] = unset;
  }
  ++rows_;
}

void MonitorFile::append_row(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::invalid_argument("monitors: a row of " + std::to_string(row.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  pending_ = row;
  end_row();
}

void MonitorFile::flush() const {
  formats::atomic_write(path_, formats::Overwrite::allow, [&](const std::filesystem::path& temporary) {
    h5::Writer w(temporary);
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

void MonitorFile::truncate(std::size_t rows) {
  if (rows > rows_) throw std::invalid_argument("monitors: cannot truncate " + std::to_string(rows_) + " rows to " + std::to_string(rows));
  for (auto& v : values_) v.resize(rows);
  rows_ = rows;
}

MonitorFile MonitorFile::read(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& message) { throw formats::InputError(formats::Diagnostic{path, 0, "", message}); };
  if (!std::filesystem::exists(path)) fail("monitor file not found");
  MonitorFile file(path);
  try {
    h5::Reader r(path);
    if (r.text_attribute("/", "format") != format_name) fail("not a slidewave monitor file (no format attribute)");
    const auto rows = static_cast<std::size_t>(r.int_attribute("/", "rows"));
    for (const auto& name : r.links("/")) {
      file.add_column({name, r.text_attribute(name, "units"), r.text_attribute(name, "description")});
      file.values_.back() = r.doubles(name);
      if (file.values_.back().size() != rows) fail("column '" + name + "' has " + std::to_string(file.values_.back().size()) +
                                                   " rows, the file says " + std::to_string(rows) + " (truncated?)");
    }
    file.rows_ = rows;
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(std::string("unreadable monitor file: ") + e.what());
  }
  return file;
}

}  // namespace slidewave::solver::output
