// run/monitors.h5, the one writer and reader: one row per sampled state (t = 0, then every
// accepted step), one named float64 column per quantity. The step driver declares the
// scheme's columns (time, dt, iterations, residuals, volume per material, energies, escaped
// volume, ...) and those of the probes and sections (run_monitors.hpp); slidewave post reads
// the file back with read().
//
// Layout (docs/results-layout.md): one 1D dataset per column at the root, named by the
// column, chunked (1024 rows) with an unlimited maximum size, text attributes `units` and
// `description`; columns in creation order (tracked); root attributes `format` =
// "slidewave monitors" and `rows`. No object timestamps: the same rows give the same bytes.
//
// Rows live in memory and write() rewrites the whole file through a temporary name and a
// rename. Why not append in place: an interrupted run would leave a file whose last row is
// half-written, and a restarted run (rows of the checkpoint, then new ones) would not give
// the same bytes as an uninterrupted one, which issue 8 requires; a whole rewrite from the
// same rows does. The cost is small: 100k steps x 50 columns is 40 MB, written at each
// snapshot and checkpoint.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace slidewave::solver::monitors {

struct Column {
  std::string name;   // e.g. "section.B.water_discharge"; no '/'
  std::string units;  // UDUNITS spelling, e.g. "m3 s-1"
  std::string description;
};

class MonitorTable {
 public:
  MonitorTable() = default;
  explicit MonitorTable(std::vector<Column> columns);

  // Declares a column and returns its index. Columns are all declared before the first row;
  // a name declared twice is a programming error (std::invalid_argument).
  std::size_t add_column(const Column& column);
  void add_columns(const std::vector<Column>& columns);
  // One value per column, in order.
  void append_row(const std::vector<double>& row);
  // Restart: keeps only the first `rows` rows.
  void truncate(std::size_t rows);

  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<double>& values(std::size_t column) const { return values_.at(column); }
  // The values of the column named `name`; throws std::out_of_range when there is none.
  const std::vector<double>& values(const std::string& name) const;
  // Index of the column named `name`; throws std::out_of_range when there is none.
  std::size_t column_index(const std::string& name) const;
  std::size_t rows() const { return rows_; }

  // Writes the file atomically (formats::atomic_write; the previous file stays until the
  // new one is complete). Throws std::runtime_error naming the file on an I/O error.
  void write(const std::filesystem::path& path) const;
  // Throws formats::InputError naming the file when it is missing, not a monitor file, or
  // its columns disagree with its row count (truncated).
  static MonitorTable read(const std::filesystem::path& path);

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<double>> values_;  // by column
  std::size_t rows_ = 0;
};

}  // namespace slidewave::solver::monitors
