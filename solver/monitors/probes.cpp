#include "solver/monitors/probes.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "solver/monitors/simplex_geometry.hpp"

namespace slidewave::solver::monitors {

namespace {

template <int Dim>
Vec<Dim> point_of(const ProbeSpec& probe) {
  Vec<Dim> q;
  for (int k = 0; k < Dim; ++k) q[k] = probe.position[k];
  return q;
}

// The horizontal position of a gauge, in the form vertical_span takes it.
double horizontal_of(const ProbeSpec& probe, std::integral_constant<int, 2>) { return probe.position[0]; }
std::array<double, 2> horizontal_of(const ProbeSpec& probe, std::integral_constant<int, 3>) {
  return {probe.position[0], probe.position[1]};
}

}  // namespace

template <int Dim>
ProbeSampler<Dim>::ProbeSampler(std::vector<ProbeSpec> probes, std::vector<MaterialRole> roles)
    : probes_(std::move(probes)), roles_(std::move(roles)) {}

// One pass over the elements for all probes: an element is tested only against the probes
// inside its bounding box. The first element found holds a point probe; elements sharing
// a facet with the probe on it interpolate the same P1 value, so which one is immaterial.
template <int Dim>
std::vector<ProbeValues<Dim>> ProbeSampler<Dim>::sample(const ParticleMesh<Dim>& mesh) const {
  std::vector<ProbeValues<Dim>> out(probes_.size());
  std::vector<bool> located(probes_.size(), false);
  std::vector<double> water_top(probes_.size(), kNaN), water_bottom(probes_.size(), kNaN);
  const auto& nodes = mesh.nodes;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const std::int32_t material = mesh.elements.material[e];
    const MaterialRole role = (material >= 0 && static_cast<std::size_t>(material) < roles_.size())
                                  ? roles_[static_cast<std::size_t>(material)]
                                  : MaterialRole::other;
    if (role == MaterialRole::other) continue;
    SimplexPoints<Dim> x;
    SimplexVectors<Dim> v;
    std::array<std::size_t, Dim + 1> id;
    Vec<Dim> lo, hi;
    lo.fill(1e300);
    hi.fill(-1e300);
    for (int a = 0; a <= Dim; ++a) {
      id[a] = static_cast<std::size_t>(mesh.elements.nodes[e][a]);
      x[a] = nodes.x[id[a]];
      v[a] = nodes.v[id[a]];
      for (int k = 0; k < Dim; ++k) { lo[k] = std::min(lo[k], x[a][k]); hi[k] = std::max(hi[k], x[a][k]); }
    }
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      const ProbeSpec& probe = probes_[p];
      bool in_box = true;
      for (int k = 0; k < (probe.surface_gauge ? Dim - 1 : Dim); ++k)
        in_box = in_box && probe.position[k] >= lo[k] && probe.position[k] <= hi[k];
      if (!in_box) continue;
      if (probe.surface_gauge) {
        if (role != MaterialRole::water) continue;
        const auto span = vertical_span(x, v, horizontal_of(probe, std::integral_constant<int, Dim>{}));
        if (!span) continue;
        water_top[p] = std::fmax(water_top[p], span->top);
        water_bottom[p] = std::fmin(water_bottom[p], span->bottom);
        continue;
      }
      if (located[p]) continue;
      const auto l = barycentric<Dim>(x, point_of<Dim>(probe));
      if (!l) continue;
      located[p] = true;
      ProbeValues<Dim>& value = out[p];
      value.material = material;
      value.pressure = 0.0;
      value.velocity.fill(0.0);
      for (int a = 0; a <= Dim; ++a) {
        value.pressure += (*l)[a] * nodes.p[id[a]];
        for (int k = 0; k < Dim; ++k) value.velocity[k] += (*l)[a] * v[a][k];
      }
    }
  }
  for (std::size_t p = 0; p < probes_.size(); ++p) {
    if (!probes_[p].surface_gauge) {
      if (!located[p]) out[p].velocity.fill(kNaN);
      continue;
    }
    out[p].surface_elevation = water_top[p];
    out[p].depth = std::isnan(water_top[p]) ? 0.0 : water_top[p] - water_bottom[p];
  }
  return out;
}

template class ProbeSampler<2>;
template class ProbeSampler<3>;

}  // namespace slidewave::solver::monitors
