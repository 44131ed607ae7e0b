// Point probes and surface gauges, sampled every step.
//
// A point probe reports the pressure and velocity interpolated (P1) in the element that
// contains it; NaN while no water or slide element contains it (the point is in air).
// A surface gauge reports, on the vertical through its horizontal position, the water-
// surface elevation (top of the water column, NaN when dry) and the water depth (top minus
// bottom of the water column, 0 when dry), like a wave gauge of a flume.
#pragma once

#include <vector>

#include "solver/mesh/particle_mesh.hpp"
#include "solver/monitors/monitor_spec.hpp"

namespace slidewave::solver::monitors {

template <int Dim>
struct ProbeValues {
  // point probe
  double pressure = kNaN;
  Vec<Dim> velocity{};
  std::int32_t material = -1;  // material of the element holding the probe; -1 in air
  // surface gauge
  double surface_elevation = kNaN;
  double depth = 0.0;
};

template <int Dim>
class ProbeSampler {
 public:
  ProbeSampler(std::vector<ProbeSpec> probes, std::vector<MaterialRole> roles);
  std::vector<ProbeValues<Dim>> sample(const ParticleMesh<Dim>& mesh) const;
  const std::vector<ProbeSpec>& probes() const { return probes_; }

 private:
  std::vector<ProbeSpec> probes_;
  std::vector<MaterialRole> roles_;
};

extern template class ProbeSampler<2>;
extern template class ProbeSampler<3>;

}  // namespace slidewave::solver::monitors
