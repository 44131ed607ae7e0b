// The PFEM remeshing of every time step (reference paper Sec. 2.3.2, Idelsohn et al. 2004).
//
// The elements of the previous step are forgotten; only the nodes and their values are kept.
// A Delaunay triangulation (CGAL) of ALL nodes, fluid and rigid, gives the convex hull of the
// cloud filled with simplices. The alpha-shape criterion then recovers the actual domain:
// a simplex whose circumradius R exceeds alpha times the mean mesh size h of its nodes spans
// a gap between nodes that are not neighbours in the continuum (a splash, the air above a
// wave, the space between two blobs) and is dropped. Simplices made only of rigid nodes are
// walls, not fluid, and are dropped too, except the wedges where two walls meet under water
// (see filter_cells in remesh.cpp: they hold water, and dropping them loses volume). The faces of the kept mesh that belong to a single
// kept simplex are its boundary; those with at least one non-rigid node are free surface.
// Fluid nodes left in no simplex are isolated: the scheme moves them ballistically.
//
// Wetting (RemeshSettings::wall_contact_distance): the walls are nodes of the cloud, so the
// alpha shape also joins a free surface to the wall nodes above it (the terrain above a
// lake's shore, a dam's face above the water): those cells span air, and kept as water they
// raise the free surface to the wall nodes, out of level (measured on the Vajont demo, 60 m:
// +3.4 % of the lake at the first remesh, 25 m up the dam, the lake at rest moving at
// 2.6 m/s after 1 s). So, when the rule is on (wall_contact_distance > 0: off by default, the
// lab cases were measured without it; the real-terrain cases set 0.6), a wall node is wet
// when it is in an element of the previous mesh
// (prep's part elements at the start), dry otherwise; a cell with a fluid node and a dry
// wall node is kept only if one of its fluid nodes touches one of its dry wall nodes, closer
// than wall_contact_distance times the wall node's h (0.6: a fluid node reaching a wall face
// of edge h anywhere is within 0.58 h of one of its corners), and a wedge of wall nodes only
// if all are wet. A flow wets the walls it reaches; a free surface at rest never climbs them.
// A cell of fluid and wet wall nodes that fails the alpha test by its shape only (no edge
// longer than the regular simplex alpha admits) is kept: it is the contact with a wall of
// coarse or uneven nodes, and dropped it would open a free surface on the wall under water.
// Without a previous mesh (a first build from nodes only) every wall node counts as wet.
//
// Walls (RemeshSettings::wall_touch_distance, off by default): the alpha shape of the moved
// nodes also bridges the water's surface to wall nodes it has not reached, wet or dry: the
// floor nodes ahead of a front, the side-wall nodes above a tongue. Each remesh then held
// more than the step's mesh, and the volume correction took it back from the whole free
// surface: measured on cases/dambreak-3d at a/10 (main 38ecf77, the nodes' shares of the
// elements binned by h, summed over the remeshes to T = 3), the rebuilds made +17 % of the
// water, +14 % of it in the layer of elements at the walls (side walls +8 %, floor +7.6 %),
// and the correction took 14.5 % from the surface away from the walls: water moved from the
// tongue's top into slow wall layers, the strips next to the side walls 8-15 % behind the
// middle. So a cell with rigid nodes whose centroid lies in none of the previous elements
// around its nodes (the previous mesh at the moved nodes, before node management) is kept
// only where one of its fluid nodes touches one of its rigid nodes (closer than
// wall_touch_distance times that node's h: 0.6, as the wetting rule): reconnection inside
// the previous domain passes, a flow that reaches a wall wets it, and the contact line
// follows the fluid's nodes instead of running ahead of them. Measured (dambreak-3d medium,
// until T = 3): rebuilds +20.4 -> +1.0 % of the water (2D at a/10: +5.6 -> +1.5 %), the
// strips across the tank even (T = 1.5: within 6 % of each other, were 15 %). Where water
// leaves a wall the stretched cells still go by the alpha test, so a contact line that only
// recedes loses a wedge per wall node (tests/unit/remesh/test_remesh_contact_line.cpp).
//
// Mesh quality (RemeshSettings::manage_nodes): nodes move with the flow, so they bunch up
// where the flow converges and spread where it stretches. Decided on the mesh of the
// previous step (mesh.elements and the flags of the last remesh, with the nodes where the
// step moved them), before the new Delaunay build, so that the build sees the final nodes:
//   - a fluid node that comes closer than removal_distance * h to a neighbour is removed,
//     but only if it is an interior node (not free surface, not on a wall, not isolated):
//     removing an interior node does not move the boundary of the domain, so the volume is
//     kept; the node with the higher index of a close pair goes (deterministic), rigid
//     nodes never; exact duplicates (Delaunay keeps only one of coincident points) are
//     always removed;
//   - a node is inserted at the midpoint of the longest edge (not a wall edge, nor an edge
//     from a free-surface node to a wall node that no fluid below the surface reaches: see
//     splittable in remesh.cpp, nor an edge that runs through a wall face of the input mesh,
//     ParticleMesh::walls, whose midpoint would start under the terrain: then no node;
//     midpoint_behind_wall) of an
//     element that grew too large (measure above insertion_size_ratio^Dim times that of a
//     regular simplex of edge h) or too stretched (longest edge above
//     insertion_edge_ratio * sqrt(Dim) * h, before the alpha test would drop it). The
//     midpoint lies on its edge, so the domain does not change (on a boundary edge it
//     stays on the boundary); the P1 interpolation there is the mean of the two end
//     values (velocity, pressure, h, the scheme's history); the new node takes the
//     element's material. An edge shared by several such elements is split once.
// The first remesh of a run (no elements yet) only builds the mesh.
// Node removal and insertion renumber the nodes: every Nodes array is compacted (survivors in
// their previous order, then the inserted nodes), so callers index only by the new numbers.
//
// Element material, with several materials: the material of the previous mesh there. An
// element that was already an element keeps its material; another takes the material of the
// previous element holding its centroid (searched among those around its nodes). Nodes carry
// one material each, so the nodes of an interface belong to one side only (prep gives them
// to the first part listed): a vote of the nodes would move the layer of elements next to
// the interface to that side at every remesh (3-5% of a material at the first step, issue 4).
// Only where the previous mesh did not reach (new elements at the free surface, no previous
// mesh) does the vote decide: the majority material of the simplex's fluid nodes, a tie to
// the lowest material index; rigid nodes do not vote. A kept wall wedge (no fluid node) takes
// the material of a neighbouring kept simplex. With one material nothing of this runs. What
// this all-or-nothing rule moves between materials is given back by the interface balance
// (Material interfaces, below).
//
// Volume (RemeshSettings::conserve_volume): the rebuilt mesh does not cover exactly the
// domain of the previous one. Measured on the 2D dam break (bench/remesh
// remesh_volume_audit), the remeshes created +9.9% of the water by T = 2.6 (the scheme's
// steps -1.7%): wetting the floor ahead of the front (a wedge floor-floor-fluid each time the
// front passes a floor node), elements of one wall node and two surface nodes at the walls,
// and the gaps that node insertion narrows at the free surface; a smaller alpha does not
// remove them (1.15: +9.3%). So after the rebuild, the fluid nodes on the free surface (on a
// face of fluid nodes only) move along their outward normal, by one offset per material
// (Newton, the derivative being that material's free-surface measure), until each material
// has the volume the previous mesh had over the same nodes: the remesh then conserves
// volume, and the scheme's steps alone change it. The first remesh of a mesh the remesher
// did not build (a cloud of nodes, or prep's part elements) has no previous Delaunay domain:
// with RemeshSettings::initial_volume (the fluid region's volume per material: the tank of
// a test, prep's elements) it is corrected to that volume the same way (the 3D dam-break
// tank, nodes only: +4.1% at the first remesh without, the wedges from the column's surface
// to the wall nodes one lattice step above and ahead); without, the first Delaunay domain,
// wedges included, is the PFEM domain. The offset is bounded by
// max_surface_offset h per remesh (first_surface_offset h on that first remesh: its wedges are
// a layer of elements along every edge where the surface meets a wall) (what is left stays: a splash landing is corrected only by a
// thin layer), and by its elements (none may lose more than half its measure; see Slivers
// for theirs); a node whose move turns an element over anyway is pinned, and one the move
// would take through a wall (or within the wall contact's clearance of it,
// solver/mesh/wall_contact.hpp) stops there and is pinned: the other nodes of its material
// carry its share. Kratos' PFEM offsets the free surface the same way against
// the initial volume; here the reference is the previous mesh, so that the scheme's own
// volume error stays visible.
//
// Material interfaces (RemeshSettings::balance_materials, issue 4): an interface between
// two materials inside the fluid (a slide under water) is no free surface, and a material's
// volume changes there in two ways: (1) where Delaunay reconnects the interface, a new
// element takes all or nothing of the material at its centroid: a whole element gained or
// lost (2D stirred block, tests/unit/remesh/test_submerged_volume.cpp: -4.1% of the slide
// over 100 remeshes; Rzadkiewicz at h = 10 cm: sand -64%); (2) the scheme's step moves the
// interface nodes with a velocity that is divergence-free only weakly (P1-P1 with FIC), and
// one material's elements swell while the other's shrink (Rzadkiewicz at h = 10 cm, once (1)
// is fixed: +3.6% of the sand over the run, taken from the water). So the correction above
// has a third kind of node group: the interior nodes of the interface of each pair of
// materials a < b (fluid nodes on a face shared by an element of a and one of b, on no
// boundary face), moved along the normal from a into b by one offset per pair. Such a move
// changes how the domain is shared between a and b, never the domain. All groups are solved
// together: Newton on the exact Jacobian (a simplex's measure is affine in each vertex),
// each material's error relative to its volume. The targets: each material's volume in the
// previous mesh, except that where materials touch (an interface face exists) the step's
// change of the whole is shared between them in proportion to their volumes at the step
// start (the previous mesh at Nodes::x_old, which the caller must set to the positions the
// mesh was handed on at, as the time loop does): the scheme's volume error stays visible,
// what the step moved from one material to the other is given back. Bodies that do not
// touch keep their own change, as with one material. A node's offset is bounded so that
// none of its elements loses more than half its measure (a sliver holds its nodes nearly
// still instead of being turned over and pinning them), and by max_surface_offset h. On the
// first remesh of prep's mesh the interfaces are balanced too (the free surface is not),
// the new domain going to the material the vote gave it.
//
// Slivers: the Delaunay tetrahedralization of nearly co-spherical nodes (a lattice, as the
// lab cases start from, moved by a step) holds flat slivers, four nearly co-planar nodes
// whose circumsphere passes the alpha test (solver/mesh/geometry.hpp, is_flat_sliver;
// measured on the 3D dam break at h = a/5: none at the first remesh of the exact lattice,
// 76 at the second, ~100 for the next 0.5 in T). Their volume is a rounding, so they are
// handled by where they are, not by the alpha test:
//   - on the boundary (two or more faces towards dropped cells) a sliver is dropped: the
//     boundary then runs over its other faces, through the same nodes (filter_cells,
//     drop_surface_slivers). Kept, it lay in the free surface, where the volume correction
//     could move none of its nodes without turning it over;
//   - inside the mesh it stays (dropped, it would open a hole whose nodes the scheme would
//     take for free surface). The volume correction lets it turn over as far as it stays a
//     sliver, and counts it with its signed measure (restore_volume); the scheme keeps only
//     its pressure-velocity coupling and mass (SchemeSettings::exclude_slivers).
// In 2D a flat triangle has a circumradius far above alpha h: no kept element is one.
//
// Orientation: elements are positively oriented (counter-clockwise triangles, tetrahedra with
// positive volume); boundary faces are oriented with the outward normal (2D: edge a->b has
// the domain on its left; 3D: (b-a)x(c-a) points out of the domain).
//
// Deterministic: the same nodes give the same elements in the same order (CGAL's spatial sort
// uses a fixed-seed shuffle; the single-threaded insertion and the iteration are ordered).
#pragma once

#include <cstddef>
#include <vector>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver {

struct RemeshSettings {
  double alpha = 1.3;                 // alpha-shape parameter (case: solver.alpha)
  bool manage_nodes = true;           // node removal and insertion for mesh quality
  double removal_distance = 0.5;      // fraction of h below which an interior fluid node goes
  double insertion_size_ratio = 1.5;  // element size / h above which a node is inserted
  double insertion_edge_ratio = 1.15; // longest edge / (sqrt(Dim) h) above which a node is inserted
  bool conserve_volume = true;        // restore each material's volume after the rebuild (see above)
  double max_surface_offset = 0.25;   // bound of that correction per remesh, in units of a node's h
  // The same bound on the first remesh of prep's part elements, corrected to initial_volume:
  // its wedges from the fluid's surface to the wall nodes above and ahead are one layer of
  // elements along every edge where the surface meets a wall (the 3D dam-break column at
  // h = a/6: +9.4%, of which 0.25 h gave back 4.4%; cases/dambreak-3d/README.md).
  double first_surface_offset = 1.0;
  // Volume per material of the initial fluid region (m^3, m^2 in 2D; index = material), the
  // target of the first remesh of a mesh the remesher did not build (see "Volume"): a point
  // cloud has no volume of its own, and prep's part elements have theirs. Empty: no target,
  // that first Delaunay domain is the PFEM domain.
  std::vector<double> initial_volume;
  // Wetting (see above): a dry wall node joins the fluid only where a fluid node comes closer
  // than this times the wall node's h (0.6 where used); 0, the default, turns the rule off
  // (every wall node counts as wet), as the lab cases were measured (case key
  // solver.wall_contact_distance).
  double wall_contact_distance = 0.0;
  // New wall cells (see "Walls"): a cell joining fluid to rigid nodes outside the previous
  // mesh's domain is kept only where one of its fluid nodes comes closer than this times the
  // rigid node's h to one of its rigid nodes (0.6 where used); 0, the default, turns the rule
  // off (the alpha shape alone; case key solver.wall_touch_distance): on every case it moved
  // the slides of fritz-2d and rzadkiewicz-3d, the narrow slip channel and the restart's
  // open flume out of their bounds (ctest, session 8).
  double wall_touch_distance = 0.0;
  bool balance_materials = true;      // balance each material's volume across material interfaces (see above)
  // Absolute targets of the volume correction, by material index (case key
  // solver.volume_reference = "initial"): when given (> 0 for a material), that material is
  // brought back to it instead of to its volume in the previous mesh, so that the scheme's
  // own volume error is given back as well, as Kratos' PFEM does against the initial volume.
  // The caller passes the volume at t = 0 minus what has left the domain. Only where the free
  // surface is corrected (not on the first remesh of prep's mesh), within max_surface_offset.
  std::vector<double> reference_volume;
};

struct RemeshStats {
  std::size_t delaunay_cells = 0;     // finite simplices of the final triangulation
  std::size_t elements = 0;           // kept after the filters
  std::size_t dropped_alpha = 0;      // removed by the alpha criterion
  std::size_t dropped_rigid = 0;      // made only of rigid nodes
  std::size_t dropped_dry = 0;        // joining fluid to a dry wall node it does not touch (wetting)
  std::size_t dropped_bridges = 0;    // joining fluid to wall nodes outside the previous domain (Walls)
  std::size_t dropped_slivers = 0;    // flat slivers on the boundary (see "Slivers")
  std::size_t slivers = 0;            // flat slivers kept inside the mesh, after the correction
  std::size_t boundary_faces = 0;
  std::size_t free_surface_faces = 0;
  std::size_t free_surface_nodes = 0;
  std::size_t isolated_nodes = 0;
  std::size_t nodes_removed = 0;
  std::size_t nodes_inserted = 0;
  // Volume (area in 2D) of the fluid: of the previous mesh over the nodes handed in (0 when
  // there is none), of the rebuilt mesh, and after the volume correction.
  double volume_before = 0.0, volume_rebuilt = 0.0, volume_after = 0.0;
  // The same by material (index; one more entry at the end: elements of no material): the
  // rebuild's change (rebuilt - before, 0 without a previous mesh) and what the volume
  // correction then gave back (after - rebuilt: the free-surface offsets and the interface
  // balance, which only moves volume between materials). The monitors' rebuild_volume.* and
  // correction_volume.* columns.
  std::vector<double> rebuild_volume_per_material, correction_volume_per_material;
  std::size_t surface_nodes_moved = 0;  // by the volume correction
  std::size_t wall_contacts = 0;        // of those, stopped at a wall (solver/mesh/wall_contact.hpp)
  double max_surface_offset = 0.0;      // largest correction displacement / h of its node
  std::size_t interface_nodes_moved = 0;  // by the balance of the material interfaces
  double max_interface_offset = 0.0;      // largest balance displacement / h of its node
  std::size_t materials_transferred = 0;  // elements whose material came from the previous mesh
  double seconds_delaunay = 0.0;      // triangulation (first build)
  double seconds_total = 0.0;         // whole remesh
};

template <int Dim>
RemeshStats remesh(ParticleMesh<Dim>& mesh, const RemeshSettings& settings);

// Only the Delaunay triangulation of the nodes, nothing else (the reference of bench/remesh).
// Returns the number of finite simplices.
template <int Dim>
std::size_t bare_delaunay(const Nodes<Dim>& nodes);

}  // namespace slidewave::solver
