#include "preproc/raster_fit.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <stdexcept>

namespace slidewave::preproc {

std::vector<double> least_squares_fit(const std::vector<std::array<double, 2>>& xy,
                                      const std::vector<std::array<int, 3>>& triangles, const ElevationGrid& grid,
                                      const std::vector<double>& values, std::array<double, 2> origin,
                                      const std::vector<double>& sampled) {
  const int n = static_cast<int>(xy.size());
  const double cell_area = grid.cell_area();
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd lumped = Eigen::VectorXd::Zero(n);
  for (const auto& t : triangles) {
    const auto &a = xy[t[0]], &b = xy[t[1]], &c = xy[t[2]];
    const double area = 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    for (int k = 0; k < 3; ++k) lumped[t[k]] += area / 3.0;
    for_cells_in_triangle(grid, origin, a, b, c, [&](int col, int row, double l0, double l1, double l2) {
      const double v = values[static_cast<std::size_t>(row) * grid.grid.columns + col];
      const double l[3] = {l0, l1, l2};
      for (int i = 0; i < 3; ++i) {
        rhs[t[i]] += cell_area * l[i] * v;
        for (int j = 0; j < 3; ++j) entries.emplace_back(t[i], t[j], cell_area * l[i] * l[j]);
      }
    });
  }
  // Weak pull towards the sampled values (1 % of the lumped mass).
  const double pull = 0.01;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, pull * lumped[i]);
    rhs[i] += pull * lumped[i] * sampled[i];
  }
  Eigen::SparseMatrix<double> normal(n, n);
  normal.setFromTriplets(entries.begin(), entries.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
  solver.setTolerance(1e-12);
  solver.setMaxIterations(20000);
  solver.compute(normal);
  Eigen::VectorXd guess(n);
  for (int i = 0; i < n; ++i) guess[i] = sampled[i];
  const Eigen::VectorXd fitted = solver.solveWithGuess(rhs, guess);
  if (solver.info() != Eigen::Success && solver.error() > 1e-8)
    throw std::runtime_error("the least-squares fit of the DEM onto the plan mesh did not converge");
  return {fitted.data(), fitted.data() + n};
}

}  // namespace slidewave::preproc
