#include "solver/monitors/simplex_geometry.hpp"

namespace slidewave::solver::monitors {

namespace {
// A point on a shared facet must be found in at least one element: accept a sliver of
// negative barycentric coordinate, relative to the element's own size.
constexpr double kInsideTolerance = -1e-10;
}  // namespace

double signed_measure(const SimplexPoints<2>& x) {
  return 0.5 * ((x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]));
}

double signed_measure(const SimplexPoints<3>& x) {
  const double ax = x[1][0] - x[0][0], ay = x[1][1] - x[0][1], az = x[1][2] - x[0][2];
  const double bx = x[2][0] - x[0][0], by = x[2][1] - x[0][1], bz = x[2][2] - x[0][2];
  const double cx = x[3][0] - x[0][0], cy = x[3][1] - x[0][1], cz = x[3][2] - x[0][2];
  return (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0;
}

std::optional<std::array<double, 3>> barycentric(const SimplexPoints<2>& x, const Vec<2>& q) {
  const double area = signed_measure(x);
  if (area == 0.0) return std::nullopt;
  std::array<double, 3> l;
  for (int a = 0; a < 3; ++a) {
    SimplexPoints<2> y = x;
    y[a] = q;  // sub-triangle opposite vertex a
    l[a] = signed_measure(y) / area;
    if (l[a] < kInsideTolerance) return std::nullopt;
  }
  return l;
}

std::optional<std::array<double, 4>> barycentric(const SimplexPoints<3>& x, const Vec<3>& q) {
  const double volume = signed_measure(x);
  if (volume == 0.0) return std::nullopt;
  std::array<double, 4> l;
  for (int a = 0; a < 4; ++a) {
    SimplexPoints<3> y = x;
    y[a] = q;  // sub-tetrahedron opposite vertex a
    l[a] = signed_measure(y) / volume;
    if (l[a] < kInsideTolerance) return std::nullopt;
  }
  return l;
}

}  // namespace slidewave::solver::monitors
