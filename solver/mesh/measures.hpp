// Measures of the filtered mesh: what the volume monitor tracks every step.
#pragma once

#include <vector>

#include "solver/mesh/geometry.hpp"
#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver {

// Area (2D) or volume (3D) of element e.
template <int Dim>
double element_measure(const ParticleMesh<Dim>& mesh, std::size_t e) {
  std::array<Vec<Dim>, Dim + 1> p{};
  for (int k = 0; k <= Dim; ++k)
    p[static_cast<std::size_t>(k)] = mesh.nodes.x[static_cast<std::size_t>(mesh.elements.nodes[e][static_cast<std::size_t>(k)])];
  return std::abs(simplex_measure<Dim>(p));
}

// Total area/volume of the elements, summed in element order (deterministic).
template <int Dim>
double total_measure(const ParticleMesh<Dim>& mesh) {
  double sum = 0.0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) sum += element_measure(mesh, e);
  return sum;
}

// Area/volume per element material (index = material; size = number of materials).
template <int Dim>
std::vector<double> measure_per_material(const ParticleMesh<Dim>& mesh) {
  std::vector<double> sum(mesh.material_names.size(), 0.0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto m = mesh.elements.material[e];
    if (m >= 0 && static_cast<std::size_t>(m) < sum.size()) sum[static_cast<std::size_t>(m)] += element_measure(mesh, e);
  }
  return sum;
}

}  // namespace slidewave::solver
