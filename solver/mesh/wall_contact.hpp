// Wall contact: a fluid node never passes through a rigid wall.
//
// Inside the mesh the walls hold the fluid through the elements that touch them: a fluid
// node moving towards the wall compresses its element with two (3D: three) wall nodes, and
// the pressure stops it. That element disappears exactly when it is needed: as the node
// comes within ~h / (8 alpha) of the wall the element's circumradius exceeds alpha h and the
// alpha-shape filter drops it (a flat sliver), and nothing then holds the node. Measured on
// the sliding block (cases/sliding-block, 20 deg bed, h = 1 cm): from 0.3 s the thinning tail
// of the block poured through the gap between two bed nodes, 326 of the 850 fluid nodes were
// below the bed at 1 s, and the rigid bed nodes, now inside the material, braked the block
// (its mean speed stalled at 1.6 m/s from 0.8 s, the closed form reaching 2.7 m/s).
//
// So every accepted step (and the remesher's surface correction) is followed by a contact
// pass: each fluid node's path of the step, the segment from its position at the step
// start to its position now, is tested against the wall faces of the input mesh
// (ParticleMesh::walls). A node whose path crosses a face is put back on the side it came
// from, at the crossing point lifted off the face by `clearance` h (never farther than it
// started), and its velocity loses the component into the wall (a perfectly inelastic
// contact; the tangential part is the scheme's business: no-slip and friction act through
// the elements at the wall). The side is the one the node came from, so no orientation of
// the faces is needed and fluid may lie on either side of a wall. Nodes are tested
// independently (the pass is deterministic and thread-count independent); a bucket grid
// over the faces keeps it at a few candidate faces per node.
#pragma once

#include "solver/mesh/particle_mesh.hpp"

#include <cstddef>
#include <vector>

namespace slidewave::solver {

template <int Dim>
class WallContact {
 public:
  WallContact() = default;
  explicit WallContact(const WallFaces<Dim>& walls);

  bool empty() const { return faces_.empty(); }

  // Puts back every fluid node whose path from `from[i]` to nodes.x[i] crosses a wall face
  // (see above); returns how many were put back. `from` is indexed like the nodes.
  std::size_t keep_on_fluid_side(const std::vector<Vec<Dim>>& from, Nodes<Dim>& nodes) const;

  // How far a point may move from `from` along the unit `direction`, up to `length`, and
  // stay `gap` off every wall face: `length` when the path crosses none, else the distance
  // along the path to where it is `gap` (at most its starting distance) off the first face
  // it crosses. For a move that is a geometric correction, not a motion (the remesher's
  // volume correction): it is bounded, nothing is put back.
  double admissible_length(const Vec<Dim>& from, const Vec<Dim>& direction, double length, double gap) const;

  // The first wall face the path from `from` to `to` crosses, for a caller that stops the
  // motion itself (the scheme's contact within its step, two_step_scheme.cpp): whether there
  // is one, its unit normal towards the side of `from`, and the distance of `from` off its plane.
  bool first_crossing(const Vec<Dim>& from, const Vec<Dim>& to, Vec<Dim>& unit_normal, double& start_distance) const;

  // Distance off the face, in units of the node's h, at which a stopped node is put.
  double clearance = 0.05;

 private:
  struct Hit {
    double t = 2.0;        // crossing parameter along the path, in (0, 1]
    Vec<Dim> unit_normal{};  // of the crossed face, pointing to the side the node came from
    double start_distance = 0.0;  // of the path's start from the face's plane
  };
  Hit first_crossing(const Vec<Dim>& from, const Vec<Dim>& to) const;
  void cells_of_box(const Vec<Dim>& lower, const Vec<Dim>& upper, std::vector<std::size_t>& out) const;

  std::vector<std::array<Vec<Dim>, Dim>> faces_;
  Vec<Dim> origin_{};
  double cell_ = 1.0;
  std::array<long, Dim> cells_{};
  std::vector<std::size_t> cell_start_;  // bucket grid, CSR: faces of cell c in [start[c], start[c+1])
  std::vector<std::size_t> cell_faces_;
};

}  // namespace slidewave::solver
