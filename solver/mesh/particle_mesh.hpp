// The PFEM point cloud and the mesh rebuilt over it every step.
// Structure of arrays of plain numbers (DESIGN.md, Solver): the element kernels, the
// remesher and the output all index the same contiguous vectors by node number.
// This header is shared by solver/fem, solver/remesh and solver/output: add fields,
// do not rename them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace slidewave::solver {

template <int Dim>
using Vec = std::array<double, Dim>;

// What a node is. Rigid nodes have a prescribed velocity (walls, terrain, dam) and are
// part of the same point cloud as the fluid nodes so that Delaunay connects them.
enum class NodeKind : std::uint8_t { fluid = 0, rigid_noslip = 1, rigid_slip = 2 };

// Names of the physical groups of DESIGN.md, as integer tags on rigid nodes and faces.
enum class BoundaryGroup : std::uint8_t { none = 0, terrain, basal, dam, wall, slip };

template <int Dim>
struct Nodes {
  std::vector<Vec<Dim>> x;          // current position (m)
  std::vector<Vec<Dim>> v;          // velocity (m/s)
  std::vector<Vec<Dim>> v_old;      // velocity at the start of the step
  std::vector<Vec<Dim>> x_old;      // position at the start of the step
  std::vector<Vec<Dim>> normal;     // outward unit normal of rigid nodes (free slip); zero else
  std::vector<double> p;            // pressure (Pa)
  std::vector<double> p_old;        // pressure at the start of the step
  std::vector<NodeKind> kind;
  std::vector<BoundaryGroup> group; // boundary group of rigid nodes
  std::vector<std::int32_t> material;     // index into the material table; -1 for rigid nodes
  std::vector<std::uint8_t> free_surface; // 1 on the free surface (set by the remesher)
  std::vector<std::uint8_t> isolated;     // 1 when no element holds the node: flies ballistically
  std::vector<double> h;            // local mesh size (m): target spacing around the node
  // Time-integration history of the two-step scheme (solver/time). The remesher gives
  // inserted nodes values interpolated like v and p; removed nodes drop theirs.
  std::vector<Vec<Dim>> a;          // acceleration at the end of the last step (m/s2)
  std::vector<double> p_rate;       // dp/dt at the end of the last step (Pa/s)

  std::size_t size() const { return x.size(); }
};

template <int Dim>
struct Elements {
  std::vector<std::array<std::int32_t, Dim + 1>> nodes;  // triangles (2D) / tetrahedra (3D)
  std::vector<std::int32_t> material;                    // material of the element (mixed rule: see fem)
  std::size_t size() const { return nodes.size(); }
};

// Faces on the boundary of the filtered mesh (edges in 2D, triangles in 3D), with the
// element they belong to; free-surface faces are those not lying on a rigid boundary.
template <int Dim>
struct BoundaryFaces {
  std::vector<std::array<std::int32_t, Dim>> nodes;
  std::vector<std::int32_t> element;
  std::vector<std::uint8_t> free_surface;
  std::size_t size() const { return nodes.size(); }
};

template <int Dim>
struct ParticleMesh {
  Nodes<Dim> nodes;
  Elements<Dim> elements;
  BoundaryFaces<Dim> boundary;
  std::vector<std::string> material_names;  // index = Nodes::material
};

}  // namespace slidewave::solver
