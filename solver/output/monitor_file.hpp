// run/monitors.h5: one row per time step, one named float64 column per quantity (time, dt,
// iterations, residuals, volume per material, energies; probes and sections add theirs).
//
// Layout (docs/results-layout.md): one 1D dataset per column at the root, named by the
// column, chunked with an unlimited maximum size (extendible by readers and tools), with
// text attributes `units` and `description`; columns in creation order (tracked); root
// attributes `format` = "slidewave monitors", `rows`.
//
// Rows live in memory and flush() rewrites the whole file through a temporary name and a
// rename. Why not append in place: an interrupted run would leave a file whose last row is
// half-written, and a restarted run (truncate to the checkpoint's rows, then append) would
// not give the same bytes as an uninterrupted one, which issue 8 requires; a whole
// rewrite from the same rows does. The cost is small: 100k steps x 50 columns is 40 MB,
// flushed at each snapshot.
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace slidewave::solver::output {

struct MonitorColumn {
  std::string name;         // e.g. "volume.water", "probe.P1.eta"
  std::string units;        // UDUNITS spelling: "s", "m3", "J", "1"
  std::string description;  // one line
};

class MonitorFile {
 public:
  explicit MonitorFile(std::filesystem::path path);

  // Declares a column and returns its index. Columns added after rows were appended are
  // NaN in the earlier rows. Adding an existing name returns the existing column.
  std::size_t add_column(const MonitorColumn& column);
  // Index of a column; throws std::out_of_range when there is none.
  std::size_t column(const std::string& name) const;

  // Values of the row being built; unset columns are NaN when the row is ended.
  void set(std::size_t column, double value);
  void set(const std::string& name, double value) { set(column(name), value); }
  void end_row();
  // A whole row at once, one value per column in order.
  void append_row(const std::vector<double>& row);

  // Writes the file atomically (call at each snapshot, checkpoint and at the end).
  void flush() const;

  // Restart: keep only the first `rows` rows (those of the checkpoint).
  void truncate(std::size_t rows);
  // Restart: the columns and rows of an existing monitors.h5; writes go back to `path`.
  static MonitorFile read(const std::filesystem::path& path);

  std::size_t rows() const { return rows_; }
  const std::vector<MonitorColumn>& columns() const { return columns_; }
  const std::vector<double>& values(std::size_t column) const { return values_.at(column); }
  const std::vector<double>& values(const std::string& name) const { return values_.at(column(name)); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<MonitorColumn> columns_;
  std::vector<std::vector<double>> values_;  // by column
  std::vector<double> pending_;              // the row being built
  std::size_t rows_ = 0;
};

}  // namespace slidewave::solver::output
