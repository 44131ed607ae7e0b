// Topology the scheme needs from the element list: boundary faces (faces held by one
// element) and which of them are free surface. The remesher fills ParticleMesh::boundary
// itself; this is for meshes that come from elsewhere (the initial gmsh mesh, tests) and
// for checking that a remeshed mesh is consistent.
#pragma once

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver::fem {

// Rebuilds mesh.boundary from mesh.elements. A boundary face is free surface unless all
// its nodes are rigid (a face on a wall is not free surface). Also sets
// nodes.free_surface (node of a free-surface face, not rigid) and nodes.isolated
// (non-rigid node in no element). Deterministic: faces sorted by their node numbers.
template <int Dim>
void update_boundary_faces(ParticleMesh<Dim>& mesh);

}  // namespace slidewave::solver::fem
