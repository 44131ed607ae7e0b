// The small part of HDF5 the monitor files need: 1D/2D float64 datasets with a unit and a
// description, scalar attributes on the root, written deterministically (no object
// timestamps: H5Pset_obj_track_times false; creation order tracked so that columns read
// back in the order they were written) and atomically (a temporary name renamed when the
// file is complete and closed).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace slidewave::solver::monitors::h5 {

struct Dataset {
  std::string name;
  std::vector<std::size_t> shape;  // {n} or {rows, columns}
  std::vector<double> values;      // row-major
  std::string units;
  std::string description;
};

struct File {
  std::vector<std::pair<std::string, double>> attributes;  // numeric root attributes
  std::vector<std::pair<std::string, std::string>> text_attributes;
  std::vector<Dataset> datasets;                           // in creation order

  const Dataset* find(const std::string& name) const;
  double attribute(const std::string& name) const;  // throws std::runtime_error when absent
};

// Writes `file` to `path` atomically (formats::atomic_write), built in memory first.
void write(const std::filesystem::path& path, const File& file);
// Reads every float dataset of the root group, and the root attributes.
File read(const std::filesystem::path& path);

}  // namespace slidewave::solver::monitors::h5
