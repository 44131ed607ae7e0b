// What prep reports about a mesh: per physical group its element count, its measure
// (length, area or volume) and the shape quality of its simplices, read from the gmsh model
// that is about to be written.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace slidewave::preproc {

struct GroupStatistics {
  int dimension = 0;
  std::string name;
  std::size_t elements = 0;
  double measure = 0.0;           // m (curves), m2 (surfaces), m3 (volumes)
  double min_quality = 0.0;       // mean-ratio quality: 1 for a regular simplex, 0 degenerate
  double mean_quality = 0.0;
  std::size_t poor_elements = 0;  // quality below 0.1
};

struct MeshStatistics {
  std::size_t nodes = 0;          // nodes of the saved (physical) elements
  std::vector<GroupStatistics> groups;  // ordered by (dimension desc, name)

  const GroupStatistics* find(const std::string& name) const;
};

// Mean-ratio quality of a triangle or tetrahedron from its vertex coordinates (3 per vertex).
double simplex_quality(const double* a, const double* b, const double* c);
double simplex_quality(const double* a, const double* b, const double* c, const double* d);

// Statistics of every physical group of the current gmsh model (a GmshSession must be open).
MeshStatistics collect_mesh_statistics();

}  // namespace slidewave::preproc
