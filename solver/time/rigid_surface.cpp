#include "solver/time/rigid_surface.hpp"

#include "solver/mesh/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace slidewave::solver {

template <int Dim>
RigidSurface<Dim>::RigidSurface(std::vector<Face> faces, double depth) : depth_(depth) {
  // Faces without plan extent (vertical walls) never hold a point: they are left out.
  for (auto& face : faces) {
    double area = 0.0;
    if constexpr (Dim == 2) {
      area = std::abs(face[1][0] - face[0][0]);
    } else {
      area = std::abs((face[1][0] - face[0][0]) * (face[2][1] - face[0][1]) - (face[2][0] - face[0][0]) * (face[1][1] - face[0][1]));
    }
    if (area > 0.0) faces_.push_back(face);
  }
  cells_.fill(1);
  if (faces_.empty()) {
    buckets_.resize(1);
    return;
  }
  std::array<double, Dim> upper{};
  lower_.fill(HUGE_VAL);
  upper.fill(-HUGE_VAL);
  double extent = 0.0;
  for (const auto& face : faces_)
    for (int d = 0; d + 1 < Dim; ++d) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const auto& p : face) lo = std::min(lo, p[d]), hi = std::max(hi, p[d]);
      lower_[d] = std::min(lower_[d], lo);
      upper[d] = std::max(upper[d], hi);
      extent += hi - lo;
    }
  // A cell about the mean face extent: a face lies in a few cells, a cell holds a few faces.
  const double size = std::max(extent / static_cast<double>(faces_.size() * (Dim - 1)), 1.0e-12);
  std::size_t total = 1;
  for (int d = 0; d + 1 < Dim; ++d) {
    cells_[d] = std::clamp<std::size_t>(static_cast<std::size_t>((upper[d] - lower_[d]) / size) + 1, 1, 4096);
    cell_size_[d] = std::max((upper[d] - lower_[d]) / static_cast<double>(cells_[d]), 1.0e-12);
    total *= cells_[d];
  }
  buckets_.resize(total);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    std::array<std::size_t, Dim> from{}, to{};
    for (int d = 0; d + 1 < Dim; ++d) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const auto& p : faces_[f]) lo = std::min(lo, p[d]), hi = std::max(hi, p[d]);
      from[d] = cell(d, lo);
      to[d] = cell(d, hi);
    }
    if constexpr (Dim == 2) {
      for (std::size_t i = from[0]; i <= to[0]; ++i) buckets_[i].push_back(f);
    } else {
      for (std::size_t j = from[1]; j <= to[1]; ++j)
        for (std::size_t i = from[0]; i <= to[0]; ++i) buckets_[j * cells_[0] + i].push_back(f);
    }
  }
}

template <int Dim>
std::size_t RigidSurface<Dim>::cell(int axis, double coordinate) const {
  const double k = std::floor((coordinate - lower_[axis]) / cell_size_[axis]);
  if (!(k > 0.0)) return 0;
  return std::min(static_cast<std::size_t>(k), cells_[axis] - 1);
}

template <int Dim>
bool RigidSurface<Dim>::height_at(const Face& face, const Vec<Dim>& x, double& z) const {
  if constexpr (Dim == 2) {
    const double dx = face[1][0] - face[0][0];
    const double s = (x[0] - face[0][0]) / dx;
    if (s < 0.0 || s > 1.0) return false;
    z = face[0][1] + s * (face[1][1] - face[0][1]);
    return true;
  } else {
    // Barycentric coordinates in plan (the caller moved the point off the edges).
    const double ax = face[1][0] - face[0][0], ay = face[1][1] - face[0][1];
    const double bx = face[2][0] - face[0][0], by = face[2][1] - face[0][1];
    const double det = ax * by - bx * ay;
    const double px = x[0] - face[0][0], py = x[1] - face[0][1];
    const double u = (px * by - bx * py) / det, v = (ax * py - px * ay) / det;
    if (u < 0.0 || v < 0.0 || u + v >= 1.0) return false;
    z = face[0][2] + u * (face[1][2] - face[0][2]) + v * (face[2][2] - face[0][2]);
    return true;
  }
}

template <int Dim>
bool RigidSurface<Dim>::below(const Vec<Dim>& x) const {
  double height = 0.0;
  Vec<Dim> normal{};
  return surface_over(x, height, normal);
}

template <int Dim>
bool RigidSurface<Dim>::surface_over(const Vec<Dim>& x, double& height, Vec<Dim>& normal) const {
  if (faces_.empty()) return false;
  for (int d = 0; d + 1 < Dim; ++d)
    if (x[d] < lower_[d] || x[d] > lower_[d] + cell_size_[d] * static_cast<double>(cells_[d])) return false;
  // The ray goes up from a point moved off the plan by a fixed fraction of a cell far below
  // any mesh size: a ray through a node or an edge of the surface (lattices, a point of the
  // surface itself) then meets exactly one of the faces that share it, not two or none.
  Vec<Dim> ray = x;
  ray[0] += 0.5772156649e-9 * cell_size_[0];
  if constexpr (Dim == 3) ray[1] += 0.3183098862e-9 * cell_size_[1];
  std::size_t bucket = cell(0, ray[0]);
  if constexpr (Dim == 3) bucket += cell(1, ray[1]) * cells_[0];
  int crossings = 0;
  std::size_t lowest = faces_.size();
  for (const auto f : buckets_[bucket]) {
    double z = 0.0;
    if (!height_at(faces_[f], ray, z) || !(z > x[Dim - 1] + depth_)) continue;
    ++crossings;
    if (lowest == faces_.size() || z < height) height = z, lowest = f;
  }
  if (crossings % 2 == 0) return false;
  const auto& face = faces_[lowest];
  if constexpr (Dim == 2) {
    normal = {-(face[1][1] - face[0][1]), face[1][0] - face[0][0]};
  } else {
    const Vec<3> a = sub(face[1], face[0]), b = sub(face[2], face[0]);
    normal = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  if (normal[Dim - 1] < 0.0) normal = scale(normal, -1.0);
  normal = scale(normal, 1.0 / std::sqrt(dot(normal, normal)));
  return true;
}

template <int Dim>
std::size_t lift_fluid_nodes(const RigidSurface<Dim>& surface, Nodes<Dim>& nodes, double clearance) {
  std::size_t lifted = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.kind[i] != NodeKind::fluid) continue;
    double height = 0.0;
    Vec<Dim> normal{};
    if (!surface.surface_over(nodes.x[i], height, normal)) continue;
    nodes.x[i][Dim - 1] = height + clearance * nodes.h[i];
    const double into = dot(nodes.v[i], normal);
    if (into < 0.0) nodes.v[i] = sub(nodes.v[i], scale(normal, into));
    ++lifted;
  }
  return lifted;
}

template std::size_t lift_fluid_nodes<2>(const RigidSurface<2>&, Nodes<2>&, double);
template std::size_t lift_fluid_nodes<3>(const RigidSurface<3>&, Nodes<3>&, double);
template class RigidSurface<2>;
template class RigidSurface<3>;

}  // namespace slidewave::solver
