// Nodes that leave the computational domain.
//
// PFEM nodes are material particles: a splash that flies over the end of a flume, water
// that overtops the AOI's edge, or a particle that tunnels through a coarse terrain in one
// step keeps flying ballistically forever (no element holds it), far from anything that
// matters. Left alone it stretches the Delaunay triangulation's bounding box, slows the
// remesher and sooner or later meets a wall at a speed that breaks the step. Such nodes
// are removed, and the volume they carried is counted (StepReport::escaped_volume_per_material)
// so that the volume balance of the run still closes:
//     volume in elements + escaped volume ~ initial volume.
//
// The domain is a box: by default the bounding box of the rigid nodes (the walls, the
// terrain, the dam: nothing can be held outside them) enlarged by `margin`; a run on real
// terrain gives the AOI instead. Optionally a node is also escaped when it is below the
// ground (`below_ground`: the CLI knows the DEM, the solver does not), which catches nodes
// that went through the terrain between two remeshes.
//
// Volume of a node: a node still in elements when it escapes (a blob falling out of the
// domain) counts for its lumped share of them, sum of V_e / (Dim + 1): summed over all nodes
// that is exactly the volume of the elements, so what leaves this way is what the volume
// monitor loses. A node in no element (spray, flying ballistically) has no volume of its
// own, and counts for c h^Dim, with h its
// spacing and c calibrated once on the initial mesh: c = (volume of the fluid elements) /
// (sum over fluid nodes of h^Dim). The initial mesh is the one place where the node cloud
// and the volume it fills are known together; c then holds for graded meshes (h varies)
// and for the mesh's own pattern (a square grid split into triangles has c = 1, the
// triangular lattice sqrt(3)/2). Without elements to calibrate on, c is the regular
// lattice's: sqrt(3)/2 in 2D, 1/sqrt(2) in 3D (face-centred cubic). Wall layers make the
// initial c a little low (boundary nodes fill half a cell): an estimate, stated as such.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver {

template <int Dim>
struct EscapeDomain {
  // Off unless asked for: a library caller may well run a fluid that no wall holds (a
  // column without a tank, to test the scheme). `slidewave run` turns it on.
  bool enabled = false;
  // 0 on every axis: the bounding box of the rigid nodes enlarged by `margin`.
  Vec<Dim> lower{}, upper{};
  // Added to the box on every side (m); <= 0: three times the largest rigid-node h.
  double margin = 0.0;
  // Optional: true when a point is under the terrain (by more than the caller's tolerance).
  std::function<bool(const Vec<Dim>&)> below_ground;
  // c of the node volume c h^Dim (see above); 0: calibrate on the mesh when resolving.
  double node_volume_factor = 0.0;

  bool has_box() const {
    for (int d = 0; d < Dim; ++d)
      if (lower[d] != 0.0 || upper[d] != 0.0) return true;
    return false;
  }
};

struct EscapeResult {
  std::size_t removed = 0;
  std::vector<double> volume_per_material;  // m3 (m2 in 2D) removed this time, by node material
};

// c of the regular lattice (no mesh to calibrate on).
template <int Dim>
double lattice_node_volume_factor();

// The box of `domain` for the mesh: the explicit box, or the rigid nodes' enlarged by the
// margin; and the node volume factor, calibrated on the mesh's fluid elements if unset.
template <int Dim>
void resolve_escape_domain(const ParticleMesh<Dim>& mesh, double fluid_element_volume, EscapeDomain<Dim>& domain);

// Removes the fluid nodes outside the (resolved) box or below the ground, compacting every
// node array (survivors keep their order) and renumbering elements and boundary faces;
// elements that held a removed node are dropped, and then the boundary faces are cleared
// (they index elements) for the caller to rebuild. `material_count` sizes the
// result's volume vector.
template <int Dim>
EscapeResult remove_escaped_nodes(ParticleMesh<Dim>& mesh, const EscapeDomain<Dim>& domain, std::size_t material_count);

}  // namespace slidewave::solver
