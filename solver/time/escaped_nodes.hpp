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
// Volume: what leaves is what the mesh loses. Every element that holds an escaping node is
// dropped with it, and its whole volume is counted (by the element's material), so that
//     volume in elements + escaped volume
// changes only by what the remesher and the scheme change, never by the removal itself.
// Counting only the escaping node's lumped share, sum of V_e / (Dim + 1), lost the rest of
// those elements: water that leaves a layer at a time (a sheet running off a flume's end)
// drops each layer's elements with the layer's nodes, but the nodes behind them keep only
// their share of what is left (measured on the open flume of tests/regression/restart:
// (volume + escaped) / initial fell to 0.64, now within 3%). The remesher does not grow the
// dropped elements back: its volume correction restores the volume of the mesh handed to it,
// the one after the removal (the boundary faces are rebuilt here so that it knows it built
// that mesh).
// A node in no element (spray, flying ballistically) counts nothing: when it separated, the
// remesher's volume correction gave the volume of the elements it left back to the mesh,
// which still holds that water; counting it again when the node leaves would count it twice
// (measured: +8% of the open flume's column). A remesher without that correction loses the
// spray's volume when it separates, and the balance shows it as the remesh's own change.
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
  // No margin in plan (all axes but the last, "up"): on a terrain the rigid nodes' plan box is
  // the AOI, and water that runs past its edge (over the dam and off the valley, over the
  // wall where the AOI cuts a lake) has left the modelled world; with the margin it fell for
  // hundreds of metres beside the terrain first (140 m/s on the Vajont demo, dt cut to 0.17 s).
  bool plan_margin = true;
  // Count only the escaping nodes' own share of the dropped elements (V_e / (Dim + 1) per
  // escaping node) instead of the whole elements (header). Right when the remesher aims at
  // the initial volume minus the escaped one (RemeshSettings::reference_volume): it refills
  // the dropped elements' room from the nodes left, so counting them whole takes their volume
  // from the lake too. Measured on the Vajont demo: 2.52e7 m3 of water "escaped" whole against
  // 6.05e6 m3 through the sections it left by (the dam, the east edge), water -13.5 % at 100 s.
  bool node_share = false;
  // Optional: true when a point is under the terrain (by more than the caller's tolerance).
  std::function<bool(const Vec<Dim>&)> below_ground;

  bool has_box() const {
    for (int d = 0; d < Dim; ++d)
      if (lower[d] != 0.0 || upper[d] != 0.0) return true;
    return false;
  }
};

struct EscapeResult {
  std::size_t removed = 0;
  std::vector<double> volume_per_material;  // m3 (m2 in 2D) removed this time, by element material
};

// The box of `domain` for the mesh: the explicit box, or the rigid nodes' enlarged by the margin.
template <int Dim>
void resolve_escape_domain(const ParticleMesh<Dim>& mesh, EscapeDomain<Dim>& domain);

// Removes the fluid nodes outside the (resolved) box or below the ground, compacting every
// node array (survivors keep their order) and renumbering elements and boundary faces;
// elements that held a removed node are dropped (their volume is the result's), and then the
// boundary faces (if the mesh had any) and the nodes' free-surface and isolated flags are
// rebuilt from the remaining elements. `material_count` sizes the result's volume vector.
template <int Dim>
EscapeResult remove_escaped_nodes(ParticleMesh<Dim>& mesh, const EscapeDomain<Dim>& domain, std::size_t material_count);

}  // namespace slidewave::solver
