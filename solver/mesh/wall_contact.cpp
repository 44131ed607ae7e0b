#include "solver/mesh/wall_contact.hpp"

#include "solver/mesh/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace slidewave::solver {
namespace {

// Relative tolerance of "the crossing point lies on the face": slightly more than the face,
// so that a path through the vertex two faces share is caught by one of them.
constexpr double on_face_tolerance = 1.0e-9;

// Unnormalized normal of a face (2D: the edge turned by +90 degrees; 3D: the cross product).
template <int Dim>
Vec<Dim> face_normal(const std::array<Vec<Dim>, Dim>& f) {
  if constexpr (Dim == 2) {
    return {-(f[1][1] - f[0][1]), f[1][0] - f[0][0]};
  } else {
    return cross(sub(f[1], f[0]), sub(f[2], f[0]));
  }
}

// Whether q, a point of the face's plane, lies on the face (with on_face_tolerance).
template <int Dim>
bool on_face(const std::array<Vec<Dim>, Dim>& f, const Vec<Dim>& normal, const Vec<Dim>& q) {
  const double tol = on_face_tolerance;
  if constexpr (Dim == 2) {
    const auto edge = sub(f[1], f[0]);
    const double s = dot(sub(q, f[0]), edge) / dot(edge, edge);
    return s >= -tol && s <= 1.0 + tol;
  } else {
    const double n2 = dot(normal, normal);
    const auto qa = sub(q, f[0]);
    const double lambda_c = dot(cross(sub(f[1], f[0]), qa), normal) / n2;
    const double lambda_b = dot(cross(qa, sub(f[2], f[0])), normal) / n2;
    return lambda_b >= -tol && lambda_c >= -tol && lambda_b + lambda_c <= 1.0 + tol;
  }
}

}  // namespace

template <int Dim>
WallContact<Dim>::WallContact(const WallFaces<Dim>& walls) : faces_(walls.corners) {
  if (faces_.empty()) return;
  // Bucket grid: cells of about the mean face size, at most a few per face.
  Vec<Dim> lower, upper;
  lower.fill(INFINITY);
  upper.fill(-INFINITY);
  double extent_sum = 0.0;
  for (const auto& f : faces_) {
    double extent = 0.0;
    for (int d = 0; d < Dim; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& corner : f) {
        lo = std::min(lo, corner[d]);
        hi = std::max(hi, corner[d]);
      }
      lower[d] = std::min(lower[d], lo);
      upper[d] = std::max(upper[d], hi);
      extent = std::max(extent, hi - lo);
    }
    extent_sum += extent;
  }
  cell_ = std::max(extent_sum / static_cast<double>(faces_.size()), 1.0e-9);
  const auto count_cells = [&] {
    long total = 1;
    for (int d = 0; d < Dim; ++d) {
      cells_[d] = std::max(1L, static_cast<long>(std::ceil((upper[d] - lower[d]) / cell_)));
      total *= cells_[d];
    }
    return total;
  };
  const long cap = 8 * static_cast<long>(faces_.size()) + 64;
  while (count_cells() > cap) cell_ *= 1.5;
  origin_ = lower;

  // Faces into every cell their (slightly enlarged) bounding box overlaps.
  std::vector<std::vector<std::size_t>> buckets(static_cast<std::size_t>(count_cells()));
  std::vector<std::size_t> cells;
  for (std::size_t k = 0; k < faces_.size(); ++k) {
    Vec<Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = hi[d] = faces_[k][0][d];
      for (const auto& corner : faces_[k]) {
        lo[d] = std::min(lo[d], corner[d]);
        hi[d] = std::max(hi[d], corner[d]);
      }
      lo[d] -= 1.0e-6 * cell_;
      hi[d] += 1.0e-6 * cell_;
    }
    cells_of_box(lo, hi, cells);
    for (const auto c : cells) buckets[c].push_back(k);
  }
  cell_start_.assign(buckets.size() + 1, 0);
  for (std::size_t c = 0; c < buckets.size(); ++c) cell_start_[c + 1] = cell_start_[c] + buckets[c].size();
  cell_faces_.reserve(cell_start_.back());
  for (const auto& bucket : buckets) cell_faces_.insert(cell_faces_.end(), bucket.begin(), bucket.end());
}

// The cells of the grid a box overlaps (none when it lies outside the grid).
template <int Dim>
void WallContact<Dim>::cells_of_box(const Vec<Dim>& lower, const Vec<Dim>& upper, std::vector<std::size_t>& out) const {
  out.clear();
  std::array<long, Dim> first{}, last{};
  for (int d = 0; d < Dim; ++d) {
    first[d] = std::max(0L, static_cast<long>(std::floor((lower[d] - origin_[d]) / cell_)));
    last[d] = std::min(cells_[d] - 1, static_cast<long>(std::floor((upper[d] - origin_[d]) / cell_)));
    if (first[d] > last[d]) return;
  }
  std::array<long, Dim> index = first;
  for (;;) {
    long flat = 0;
    for (int d = Dim - 1; d >= 0; --d) flat = flat * cells_[d] + index[d];
    out.push_back(static_cast<std::size_t>(flat));
    int d = 0;
    while (d < Dim && ++index[d] > last[d]) {
      index[d] = first[d];
      ++d;
    }
    if (d == Dim) return;
  }
}

// The first wall face the path from -> to crosses (smallest t; a tie to the lower face
// index, the candidates being visited in face order per cell and compared strictly).
template <int Dim>
typename WallContact<Dim>::Hit WallContact<Dim>::first_crossing(const Vec<Dim>& from, const Vec<Dim>& to) const {
  Hit best;
  Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    lo[d] = std::min(from[d], to[d]);
    hi[d] = std::max(from[d], to[d]);
  }
  thread_local std::vector<std::size_t> cells;
  cells_of_box(lo, hi, cells);
  std::size_t best_face = faces_.size();
  for (const auto c : cells)
    for (std::size_t j = cell_start_[c]; j < cell_start_[c + 1]; ++j) {
      const std::size_t k = cell_faces_[j];
      const auto& f = faces_[k];
      const auto normal = face_normal<Dim>(f);
      const double d0 = dot(sub(from, f[0]), normal);
      const double d1 = dot(sub(to, f[0]), normal);
      // A path that starts on the face's plane has no side to be kept on.
      if (d0 == 0.0 || (d0 > 0.0 ? d1 > 0.0 : d1 < 0.0)) continue;
      const double t = d0 / (d0 - d1);
      if (t > best.t || (t == best.t && k >= best_face)) continue;
      const auto q = add(from, scale(sub(to, from), t));
      if (!on_face<Dim>(f, normal, q)) continue;
      const double length = norm(normal);
      best.t = t;
      best.unit_normal = scale(normal, (d0 > 0.0 ? 1.0 : -1.0) / length);
      best.start_distance = std::abs(d0) / length;
      best_face = k;
    }
  return best;
}

template <int Dim>
std::size_t WallContact<Dim>::keep_on_fluid_side(const std::vector<Vec<Dim>>& from, Nodes<Dim>& nodes) const {
  if (faces_.empty()) return 0;
  const int n = static_cast<int>(std::min(from.size(), nodes.size()));
  std::size_t stopped = 0;
#pragma omp parallel for schedule(static) reduction(+ : stopped)
  for (int i = 0; i < n; ++i) {
    if (nodes.kind[i] != NodeKind::fluid) continue;
    const auto& start = from[static_cast<std::size_t>(i)];
    Hit hit = first_crossing(start, nodes.x[i]);
    if (!(hit.t <= 1.0)) continue;
    ++stopped;
    // Back on its side, then again until the corrected path crosses no face (a node driven
    // into a corner between two walls); after a few tries it stays where it started.
    Vec<Dim> target = nodes.x[i];
    for (int attempt = 0; attempt < 4 && hit.t <= 1.0; ++attempt) {
      const auto crossing = add(start, scale(sub(target, start), hit.t));
      double lift = std::min(clearance * nodes.h[i], hit.start_distance);
      if (!(lift > 0.0)) lift = 0.5 * hit.start_distance;  // a node without h
      target = add(crossing, scale(hit.unit_normal, lift));
      // The contact takes the motion into the wall out of the velocity and of the
      // acceleration history alike (the trapezoidal rule's a^n would otherwise restore it).
      const double into_wall = dot(nodes.v[i], hit.unit_normal);
      if (into_wall < 0.0) nodes.v[i] = sub(nodes.v[i], scale(hit.unit_normal, into_wall));
      const double accelerating_into = dot(nodes.a[i], hit.unit_normal);
      if (accelerating_into < 0.0) nodes.a[i] = sub(nodes.a[i], scale(hit.unit_normal, accelerating_into));
      hit = first_crossing(start, target);
    }
    nodes.x[i] = hit.t <= 1.0 ? start : target;
  }
  return stopped;
}

template <int Dim>
bool WallContact<Dim>::first_crossing(const Vec<Dim>& from, const Vec<Dim>& to, Vec<Dim>& unit_normal,
                                      double& start_distance) const {
  if (faces_.empty()) return false;
  const Hit hit = first_crossing(from, to);
  if (!(hit.t <= 1.0)) return false;
  unit_normal = hit.unit_normal;
  start_distance = hit.start_distance;
  return true;
}

template <int Dim>
double WallContact<Dim>::admissible_length(const Vec<Dim>& from, const Vec<Dim>& direction, double length, double gap) const {
  if (faces_.empty() || !(length > 0.0)) return std::max(length, 0.0);
  const Hit hit = first_crossing(from, add(from, scale(direction, length)));
  if (!(hit.t <= 1.0)) return length;
  // The distance off the face's plane falls linearly along the path, to 0 at t.
  const double lift = std::min(gap, hit.start_distance);
  if (!(hit.start_distance > 0.0)) return 0.0;
  return hit.t * length * (1.0 - lift / hit.start_distance);
}

template class WallContact<2>;
template class WallContact<3>;

}  // namespace slidewave::solver
