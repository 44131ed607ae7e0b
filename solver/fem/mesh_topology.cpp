#include "solver/fem/mesh_topology.hpp"

#include <algorithm>

namespace slidewave::solver::fem {

template <int Dim>
void update_boundary_faces(ParticleMesh<Dim>& mesh) {
  struct Face {
    std::array<std::int32_t, Dim> sorted;
    std::array<std::int32_t, Dim> nodes;
    std::int32_t element;
  };
  std::vector<Face> faces;
  faces.reserve(mesh.elements.size() * (Dim + 1));
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& element = mesh.elements.nodes[e];
    for (int skip = 0; skip < Dim + 1; ++skip) {
      Face face;
      int k = 0;
      for (int a = 0; a < Dim + 1; ++a)
        if (a != skip) face.nodes[k++] = element[a];
      face.sorted = face.nodes;
      std::sort(face.sorted.begin(), face.sorted.end());
      face.element = static_cast<std::int32_t>(e);
      faces.push_back(face);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.sorted != b.sorted ? a.sorted < b.sorted : a.element < b.element;
  });

  auto& boundary = mesh.boundary;
  boundary.nodes.clear();
  boundary.element.clear();
  boundary.free_surface.clear();
  auto& nodes = mesh.nodes;
  const std::size_t n = nodes.size();
  nodes.free_surface.assign(n, 0);
  nodes.isolated.assign(n, 1);
  for (const auto& element : mesh.elements.nodes)
    for (auto node : element) nodes.isolated[static_cast<std::size_t>(node)] = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (nodes.kind[i] != NodeKind::fluid) nodes.isolated[i] = 0;

  for (std::size_t k = 0; k < faces.size();) {
    std::size_t next = k + 1;
    while (next < faces.size() && faces[next].sorted == faces[k].sorted) ++next;
    if (next - k == 1) {
      bool all_rigid = true;
      for (auto node : faces[k].nodes) all_rigid = all_rigid && nodes.kind[static_cast<std::size_t>(node)] != NodeKind::fluid;
      boundary.nodes.push_back(faces[k].nodes);
      boundary.element.push_back(faces[k].element);
      boundary.free_surface.push_back(all_rigid ? 0 : 1);
      if (!all_rigid)
        for (auto node : faces[k].nodes)
          if (nodes.kind[static_cast<std::size_t>(node)] == NodeKind::fluid) nodes.free_surface[static_cast<std::size_t>(node)] = 1;
    }
    k = next;
  }
}

template void update_boundary_faces<2>(ParticleMesh<2>&);
template void update_boundary_faces<3>(ParticleMesh<3>&);

}  // namespace slidewave::solver::fem
