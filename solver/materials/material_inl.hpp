// Inline part of material.hpp (templates).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace slidewave::solver {

template <std::size_t N>
int element_material(const MaterialTable& /*table*/, const std::array<int, N>& node_materials) {
  int best = -1;
  int best_count = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const int candidate = node_materials[i];
    if (candidate < 0) continue;
    int count = 0;
    for (std::size_t j = 0; j < N; ++j) count += node_materials[j] == candidate ? 1 : 0;
    if (best < 0 || count > best_count || (count == best_count && candidate < best)) {
      best = candidate;
      best_count = count;
    }
  }
  return best;
}

template <std::size_t N>
double yield_pressure(const MaterialTable& table, const std::array<double, N>& nodal_pressures) {
  double mean = 0.0;
  double highest = nodal_pressures[0];
  for (double p : nodal_pressures) {
    mean += p / static_cast<double>(N);
    highest = std::max(highest, p);
  }
  const double w = table.yield_pressure_weight;
  return (1.0 - w) * mean + w * highest;
}

template <std::size_t N>
double basal_yield_pressure(const std::array<double, N>& nodal_pressures) {
  double mean = 0.0;
  for (double p : nodal_pressures) mean += p / static_cast<double>(N);
  return mean;
}

template <int Dim>
double plane_shear_rate(const std::array<std::array<double, Dim>, Dim>& L, const Vec<Dim>& n) {
  std::array<double, Dim> traction{};
  double normal = 0.0;
  for (int i = 0; i < Dim; ++i) {
    for (int j = 0; j < Dim; ++j) traction[i] += (L[i][j] + L[j][i]) * n[j];
    normal += traction[i] * n[i];
  }
  double sum = 0.0;
  for (int i = 0; i < Dim; ++i) {
    const double shear = traction[i] - normal * n[i];
    sum += shear * shear;
  }
  return std::sqrt(sum);
}

}  // namespace slidewave::solver
