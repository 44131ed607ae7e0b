// The initial PFEM point cloud from the mesh `slidewave prep` wrote (build/mesh.msh).
//
// PFEM keeps only the nodes between steps: the elements of the msh file tell which node is
// what, and are kept as the mesh of step 0 (with their part's material), which the first
// remesh replaces by its Delaunay mesh, measuring each material's volume on them.
//   - nodes of the volume (2D: surface) groups named in `parts` (`water`, `landslide`, ...)
//     become fluid nodes of that material, with the part's initial velocity (a node on the
//     interface of two parts takes the first part listed);
//   - nodes of the boundary groups `terrain`, `basal`, `dam`, `wall` become rigid no-slip,
//     nodes of `slip` rigid free-slip, with their BoundaryGroup and an outward unit normal;
//     a node that is both in a volume and on a wall is rigid (the wall wins);
//   - h, the local mesh size, is the mean length of the edges that touch the node;
//   - every facet of a rigid group is kept, by its corners, in ParticleMesh::walls: the wall
//     geometry the wall contact (solver/mesh/wall_contact.hpp) keeps fluid nodes out of.
// Nodes that are in none of these groups are not part of the simulation and are dropped.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/msh_file.hpp"
#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver {

// One [parts] entry resolved against the material table.
struct PartAssignment {
  std::string group;                         // physical group (volume in 3D, surface in 2D)
  std::int32_t material = 0;                 // index into material_names
  std::array<double, 3> initial_velocity{};  // m/s; z ignored in 2D
};

// Boundary group of a physical group name, none when the name is not a rigid boundary.
BoundaryGroup boundary_group_from_name(const std::string& name);

// Builds the point cloud. Throws formats::InputError (naming the msh file) when the mesh's
// dimension is not Dim, a part names a group the mesh does not have or that holds no element,
// a material index is out of range, or a volume group of the mesh has no part.
template <int Dim>
ParticleMesh<Dim> particle_mesh_from_msh(const formats::MshFile& msh, const std::vector<PartAssignment>& parts,
                                         std::vector<std::string> material_names);

}  // namespace slidewave::solver
