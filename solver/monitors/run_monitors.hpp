// The monitors of one run: what the step driver calls once on the initial state and after
// every step. It samples the probes, gauges and sections into one row of named columns
// (run/monitors.h5) and, in 3D, accumulates the map envelopes (run/envelopes.h5).
//
//   RunMonitors<3> monitors(spec);
//   table.add_columns(monitors.columns());          // with the scheme's own columns
//   for each step: row = monitors.sample(mesh, t);  // append to the scheme's row
//   write_envelopes(run / "envelopes.h5", *monitors.envelopes());
//
// Column names: probe.NAME.pressure|vx|vy[|vz], gauge.NAME.eta|depth,
// section.NAME.water_discharge|water_area|water_max_level|water_mean_level|wetted_width|
// slide_discharge|slide_area (docs/outputs.md).
#pragma once

#include <optional>
#include <vector>

#include "solver/mesh/particle_mesh.hpp"
#include "solver/monitors/envelopes.hpp"
#include "solver/monitors/monitor_spec.hpp"
#include "solver/monitors/monitor_table.hpp"
#include "solver/monitors/probes.hpp"
#include "solver/monitors/sections.hpp"

namespace slidewave::solver::monitors {

template <int Dim>
class RunMonitors {
 public:
  explicit RunMonitors(const MonitorSpec& spec);

  // The columns sample() fills, in order.
  const std::vector<Column>& columns() const { return columns_; }
  // Samples `mesh` at `time`: one value per column; accumulates the envelopes (3D).
  std::vector<double> sample(const ParticleMesh<Dim>& mesh, double time);
  // The envelopes (3D with an output grid), else nullptr.
  const EnvelopeMaps* envelopes() const { return envelopes_ ? &envelopes_->maps() : nullptr; }
  // Restart (solver/checkpoint): the envelope accumulator's state (none without envelopes),
  // and back. Probes and sections keep nothing between steps.
  std::optional<EnvelopeState> envelope_state() const {
    return envelopes_ ? std::optional<EnvelopeState>(envelopes_->state()) : std::nullopt;
  }
  void restore_envelopes(const EnvelopeState& state) {
    if (envelopes_) envelopes_->restore(state);
  }

 private:
  ProbeSampler<Dim> probes_;
  SectionSampler<Dim> sections_;
  std::optional<EnvelopeAccumulator> envelopes_;
  std::vector<Column> columns_;
};

extern template class RunMonitors<2>;
extern template class RunMonitors<3>;

}  // namespace slidewave::solver::monitors
