// Small vector and simplex helpers on Vec<Dim> (std::array), shared by mesh, remesh and
// output. Header-only: these are called in the innermost loops.
#pragma once

#include <algorithm>
#include <cmath>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver {

template <std::size_t N>
inline std::array<double, N> add(const std::array<double, N>& a, const std::array<double, N>& b) {
  std::array<double, N> r{};
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] + b[i];
  return r;
}
template <std::size_t N>
inline std::array<double, N> sub(const std::array<double, N>& a, const std::array<double, N>& b) {
  std::array<double, N> r{};
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] - b[i];
  return r;
}
template <std::size_t N>
inline std::array<double, N> scale(const std::array<double, N>& a, double s) {
  std::array<double, N> r{};
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] * s;
  return r;
}
template <std::size_t N>
inline double dot(const std::array<double, N>& a, const std::array<double, N>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < N; ++i) s += a[i] * b[i];
  return s;
}
template <std::size_t N>
inline double norm(const std::array<double, N>& a) { return std::sqrt(dot(a, a)); }
template <std::size_t N>
inline double distance(const std::array<double, N>& a, const std::array<double, N>& b) { return norm(sub(a, b)); }

inline std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Signed measure (area in 2D, volume in 3D) of a simplex; positive for the orientation CGAL
// gives its finite cells.
template <int Dim>
inline double simplex_measure(const std::array<Vec<Dim>, Dim + 1>& p) {
  if constexpr (Dim == 2) {
    const auto a = sub(p[1], p[0]), b = sub(p[2], p[0]);
    return 0.5 * (a[0] * b[1] - a[1] * b[0]);
  } else {
    const auto a = sub(p[1], p[0]), b = sub(p[2], p[0]), c = sub(p[3], p[0]);
    return dot(a, cross(b, c)) / 6.0;
  }
}

// Shape quality of a simplex: its measure over that of the regular simplex on its longest
// edge. 1 for the regular simplex, 0.27 for the six tetrahedra of a cube, 0.5 for the two
// triangles of a square; near 0 for a flat sliver or a needle.
template <int Dim>
inline double regular_measure_on_longest_edge(const std::array<Vec<Dim>, Dim + 1>& p) {
  double longest2 = 0.0;
  for (int a = 0; a <= Dim; ++a)
    for (int b = a + 1; b <= Dim; ++b) {
      const auto d = sub(p[static_cast<std::size_t>(a)], p[static_cast<std::size_t>(b)]);
      longest2 = std::max(longest2, dot(d, d));
    }
  return Dim == 2 ? std::sqrt(3.0) / 4.0 * longest2 : std::pow(longest2, 1.5) / (6.0 * std::sqrt(2.0));
}

template <int Dim>
inline double simplex_quality(const std::array<Vec<Dim>, Dim + 1>& p) {
  const double regular = regular_measure_on_longest_edge<Dim>(p);
  return regular > 0.0 ? std::abs(simplex_measure<Dim>(p)) / regular : 0.0;
}

// A flat sliver: quality below 0.02 (under 1% of the volume of a cube's tetrahedron on the
// same edges) with no edge shorter than a quarter of the longest, i.e. nodes spread over a
// plane, not two nodes come close (a needle, which node removal handles). The Delaunay
// tetrahedralization of nearly co-spherical nodes (a lattice moved by one step) makes them by
// the hundred: four nearly co-planar nodes of a lattice cell (solver/remesh/remesh.hpp,
// "Slivers"). Their shape-function gradients, of the order of a face area over a volume that
// is a rounding of the mesh's, are not the flow's. A flat triangle of that kind has a
// circumradius far above the alpha test's, so in 2D no kept element is one.
inline constexpr double sliver_quality = 0.02;
inline constexpr double sliver_shortest_edge = 0.25;

template <int Dim>
inline bool is_flat_sliver(const std::array<Vec<Dim>, Dim + 1>& p) {
  if (!(simplex_quality<Dim>(p) < sliver_quality)) return false;
  double shortest2 = INFINITY, longest2 = 0.0;
  for (int a = 0; a <= Dim; ++a)
    for (int b = a + 1; b <= Dim; ++b) {
      const auto d = sub(p[static_cast<std::size_t>(a)], p[static_cast<std::size_t>(b)]);
      shortest2 = std::min(shortest2, dot(d, d));
      longest2 = std::max(longest2, dot(d, d));
    }
  return shortest2 >= sliver_shortest_edge * sliver_shortest_edge * longest2;
}

// Circumradius of a simplex. 2D: R = abc / (4 A). 3D: from the circumcentre solving
// 2 [a b c]^T x = (|a|^2, |b|^2, |c|^2) with edges a, b, c from the first vertex.
// Degenerate simplices give +infinity (the alpha filter then drops them).
template <int Dim>
inline double circumradius(const std::array<Vec<Dim>, Dim + 1>& p) {
  if constexpr (Dim == 2) {
    const double a = distance(p[0], p[1]), b = distance(p[1], p[2]), c = distance(p[2], p[0]);
    const double area = std::abs(simplex_measure<2>(p));
    return area > 0.0 ? a * b * c / (4.0 * area) : INFINITY;
  } else {
    const auto a = sub(p[1], p[0]), b = sub(p[2], p[0]), c = sub(p[3], p[0]);
    const double det = 2.0 * dot(a, cross(b, c));
    if (det == 0.0) return INFINITY;
    // x = (|a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b)) / det
    const auto x = add(add(scale(cross(b, c), dot(a, a)), scale(cross(c, a), dot(b, b))), scale(cross(a, b), dot(c, c)));
    return norm(x) / std::abs(det);
  }
}

}  // namespace slidewave::solver
