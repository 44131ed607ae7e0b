// Elevations of the plan-mesh nodes from a raster. Sampling the raster at the nodes would
// cut the crest off every ridge and fill every gully narrower than the elements (the linear
// interpolant of a convex valley lies above it), so a lake meshed that way loses volume
// systematically. Instead the nodal values are the least-squares fit of the piecewise-linear
// surface to the raster's cell centres: with the constant function in the finite-element
// space, the fit keeps the raster's integral (its volume) over the mesh, and locally it is the
// surface with the least RMS misfit. A weak pull towards the sampled value keeps nodes whose
// elements hold no cell centre (elements smaller than a cell) well defined.
#pragma once

#include <array>
#include <vector>

#include "preproc/terrain_inputs.hpp"

namespace slidewave::preproc {

// `xy` and `triangles` in local coordinates (CRS = local + origin); `values` on the raster's
// grid (NaN-free inside the mesh), `sampled` the raster sampled at the nodes. Returns one
// value per node.
std::vector<double> least_squares_fit(const std::vector<std::array<double, 2>>& xy,
                                      const std::vector<std::array<int, 3>>& triangles, const ElevationGrid& grid,
                                      const std::vector<double>& values, std::array<double, 2> origin,
                                      const std::vector<double>& sampled);

// Calls `visit(col, row, l0, l1, l2)` for every cell centre inside triangle (a, b, c) (local
// coordinates), with its barycentric coordinates.
template <class Visit>
void for_cells_in_triangle(const ElevationGrid& g, std::array<double, 2> origin, std::array<double, 2> a,
                           std::array<double, 2> b, std::array<double, 2> c, Visit&& visit);

}  // namespace slidewave::preproc

#include <algorithm>
#include <cmath>

namespace slidewave::preproc {

template <class Visit>
void for_cells_in_triangle(const ElevationGrid& g, std::array<double, 2> origin, std::array<double, 2> a,
                           std::array<double, 2> b, std::array<double, 2> c, Visit&& visit) {
  const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  if (std::abs(det) < 1e-12) return;
  const auto& gt = g.grid.geotransform;
  const double xmin = std::min({a[0], b[0], c[0]}) + origin[0], xmax = std::max({a[0], b[0], c[0]}) + origin[0];
  const double ymin = std::min({a[1], b[1], c[1]}) + origin[1], ymax = std::max({a[1], b[1], c[1]}) + origin[1];
  const int c0 = std::max(0, static_cast<int>(std::ceil((xmin - gt[0]) / g.cell_width() - 0.5)));
  const int c1 = std::min(g.grid.columns - 1, static_cast<int>(std::floor((xmax - gt[0]) / g.cell_width() - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::ceil((gt[3] - ymax) / g.cell_height() - 0.5)));
  const int r1 = std::min(g.grid.rows - 1, static_cast<int>(std::floor((gt[3] - ymin) / g.cell_height() - 0.5)));
  for (int r = r0; r <= r1; ++r)
    for (int col = c0; col <= c1; ++col) {
      const auto centre = g.centre(col, r);
      const double x = centre[0] - origin[0], y = centre[1] - origin[1];
      const double l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
      const double l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
      const double l0 = 1.0 - l1 - l2;
      // Half-open on two edges so that a centre on a shared edge belongs to one triangle only.
      if (l0 < 0 || l1 < 0 || l2 < 0 || (l1 == 0 && l2 > 0) || (l2 == 0 && l0 > 0) || (l0 == 0 && l1 > 0)) continue;
      visit(col, r, l0, l1, l2);
    }
}

}  // namespace slidewave::preproc
