// Geometry of one linear simplex (triangle in 2D, tetrahedron in 3D) as the monitors need
// it: where a vertical line crosses it, where a point lies in it, and what a vertical cut
// plane leaves of it. Everything a P1 field does inside an element is linear, so the
// values carried with these points (velocity, pressure) are exact interpolations.
//
// Convention: the last coordinate is the vertical one (y in 2D, z in 3D); the "horizontal"
// coordinates are the first Dim-1.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "solver/mesh/particle_mesh.hpp"

namespace slidewave::solver::monitors {

// Where a vertical line crosses an element: the lowest and highest points of the crossing
// segment, and the velocity interpolated there.
template <int Dim>
struct VerticalSpan {
  double bottom = 0.0, top = 0.0;
  Vec<Dim> v_bottom{}, v_top{};
};

template <int Dim>
using SimplexPoints = std::array<Vec<Dim>, Dim + 1>;

template <int Dim>
using SimplexVectors = std::array<Vec<Dim>, Dim + 1>;

namespace detail {

inline double norm_sq(const Vec<2>& a) { return a[0] * a[0] + a[1] * a[1]; }
inline double norm_sq(const Vec<3>& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; }

template <int Dim>
Vec<Dim> mix(const Vec<Dim>& a, const Vec<Dim>& b, double t) {
  Vec<Dim> r;
  for (int k = 0; k < Dim; ++k) r[k] = a[k] + t * (b[k] - a[k]);
  return r;
}

// Updates `span` with a point of the vertical line at elevation z carrying velocity v.
template <int Dim>
void extend_span(VerticalSpan<Dim>& span, bool& any, double z, const Vec<Dim>& v) {
  if (!any || z < span.bottom) { span.bottom = z; span.v_bottom = v; }
  if (!any || z > span.top) { span.top = z; span.v_top = v; }
  any = true;
}

}  // namespace detail

// The vertical line at horizontal position `at` (x in 2D; x, y in 3D) through the element.
// The crossing points lie on the element's facets (edges in 2D, faces in 3D): a facet whose
// horizontal projection contains `at` is hit at the elevation interpolated on it. Facets
// seen edge-on (vertical) are skipped: their end points are also on neighbouring facets.
// Points on a shared edge are accepted by both facets, which only repeats a value: the span
// is a min/max, so no crossing is counted twice.
inline std::optional<VerticalSpan<2>> vertical_span(const SimplexPoints<2>& x, const SimplexVectors<2>& v,
                                                    double at) {
  VerticalSpan<2> span;
  bool any = false;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const double dx = x[b][0] - x[a][0];
    if (dx == 0.0) continue;
    const double t = (at - x[a][0]) / dx;
    if (t < 0.0 || t > 1.0) continue;
    detail::extend_span<2>(span, any, x[a][1] + t * (x[b][1] - x[a][1]), detail::mix<2>(v[a], v[b], t));
  }
  if (!any) return std::nullopt;
  return span;
}

inline std::optional<VerticalSpan<3>> vertical_span(const SimplexPoints<3>& x, const SimplexVectors<3>& v,
                                                    const std::array<double, 2>& at) {
  static constexpr int faces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  VerticalSpan<3> span;
  bool any = false;
  for (const auto& f : faces) {
    const Vec<3>& p0 = x[f[0]];
    const Vec<3>& p1 = x[f[1]];
    const Vec<3>& p2 = x[f[2]];
    const double e1x = p1[0] - p0[0], e1y = p1[1] - p0[1];
    const double e2x = p2[0] - p0[0], e2y = p2[1] - p0[1];
    const double det = e1x * e2y - e2x * e1y;
    const double scale = std::abs(e1x * e2y) + std::abs(e2x * e1y);
    if (scale == 0.0 || std::abs(det) <= 1e-12 * scale) continue;  // vertical face
    const double qx = at[0] - p0[0], qy = at[1] - p0[1];
    const double l1 = (qx * e2y - e2x * qy) / det;
    const double l2 = (e1x * qy - qx * e1y) / det;
    const double l0 = 1.0 - l1 - l2;
    constexpr double tol = -1e-12;
    if (l0 < tol || l1 < tol || l2 < tol) continue;
    const double z = l0 * p0[2] + l1 * p1[2] + l2 * p2[2];
    Vec<3> vel;
    for (int k = 0; k < 3; ++k) vel[k] = l0 * v[f[0]][k] + l1 * v[f[1]][k] + l2 * v[f[2]][k];
    detail::extend_span<3>(span, any, z, vel);
  }
  if (!any) return std::nullopt;
  return span;
}

// Barycentric coordinates of point q in the simplex, or nothing when q lies outside
// (with a small tolerance so that a point on a shared facet is found in one of its elements)
// or the simplex is flat.
template <int Dim>
std::optional<std::array<double, Dim + 1>> barycentric(const SimplexPoints<Dim>& x, const Vec<Dim>& q);

}  // namespace slidewave::solver::monitors
