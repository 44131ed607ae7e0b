#include "solver/monitors/simplex_geometry.hpp"

#include "solver/mesh/geometry.hpp"

namespace slidewave::solver::monitors {

namespace {
// A point on a shared facet must be found in at least one element: accept a sliver of
// negative barycentric coordinate, relative to the element's own size.
constexpr double kInsideTolerance = -1e-10;
}  // namespace

// Coordinate a is the measure of the sub-simplex with q in place of vertex a over the
// element's: the same signs as the element inside, one of them negative outside.
template <int Dim>
std::optional<std::array<double, Dim + 1>> barycentric(const SimplexPoints<Dim>& x, const Vec<Dim>& q) {
  const double measure = simplex_measure<Dim>(x);
  if (measure == 0.0) return std::nullopt;
  std::array<double, Dim + 1> l;
  for (std::size_t a = 0; a < l.size(); ++a) {
    SimplexPoints<Dim> y = x;
    y[a] = q;  // the sub-simplex opposite vertex a
    l[a] = simplex_measure<Dim>(y) / measure;
    if (l[a] < kInsideTolerance) return std::nullopt;
  }
  return l;
}

template std::optional<std::array<double, 3>> barycentric<2>(const SimplexPoints<2>&, const Vec<2>&);
template std::optional<std::array<double, 4>> barycentric<3>(const SimplexPoints<3>&, const Vec<3>&);

}  // namespace slidewave::solver::monitors
