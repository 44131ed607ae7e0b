#include "solver/monitors/run_monitors.hpp"

#include <stdexcept>

namespace slidewave::solver::monitors {

namespace {
constexpr const char* kAxes[] = {"vx", "vy", "vz"};
}

template <int Dim>
RunMonitors<Dim>::RunMonitors(const MonitorSpec& spec)
    : probes_(spec.probes, spec.roles), sections_(spec.sections, spec.roles) {
  if constexpr (Dim == 3) {
    if (spec.grid) envelopes_.emplace(*spec.grid, spec.roles, spec.wet_threshold);
  } else if (spec.grid) {
    throw std::invalid_argument("map envelopes are 3D only: a 2D run has no output grid");
  }
  // In 2D everything is per unit width: discharges in m2/s, areas in m.
  const char* discharge = Dim == 3 ? "m3 s-1" : "m2 s-1";
  const char* area = Dim == 3 ? "m2" : "m";
  for (const auto& p : probes_.probes()) {
    const std::string base = (p.surface_gauge ? "gauge." : "probe.") + p.name + ".";
    if (p.surface_gauge) {
      columns_.push_back({base + "eta", "m", "water-surface elevation at gauge " + p.name});
      columns_.push_back({base + "depth", "m", "water depth at gauge " + p.name});
    } else {
      columns_.push_back({base + "pressure", "Pa", "pressure at probe " + p.name});
      for (int k = 0; k < Dim; ++k)
        columns_.push_back({base + kAxes[k], "m s-1", std::string(kAxes[k]) + " velocity at probe " + p.name});
    }
  }
  for (const auto& s : sections_.sections()) {
    const std::string base = "section." + s.name + ".";
    columns_.push_back({base + "water_discharge", discharge, "water discharge through section " + s.name});
    columns_.push_back({base + "water_area", area, "wetted area of section " + s.name});
    columns_.push_back({base + "water_max_level", "m", "highest water elevation on section " + s.name});
    columns_.push_back({base + "water_mean_level", "m", "water-surface elevation averaged over the wetted width"});
    if constexpr (Dim == 3) columns_.push_back({base + "wetted_width", "m", "wetted width of section " + s.name});
    columns_.push_back({base + "slide_discharge", discharge, "slide discharge through section " + s.name});
    columns_.push_back({base + "slide_area", area, "slide area of section " + s.name});
  }
}

template <int Dim>
std::vector<double> RunMonitors<Dim>::sample(const ParticleMesh<Dim>& mesh, double time) {
  std::vector<double> row;
  row.reserve(columns_.size());
  const auto probe_values = probes_.sample(mesh);
  for (std::size_t p = 0; p < probe_values.size(); ++p) {
    const auto& value = probe_values[p];
    if (probes_.probes()[p].surface_gauge) {
      row.push_back(value.surface_elevation);
      row.push_back(value.depth);
    } else {
      row.push_back(value.pressure);
      for (int k = 0; k < Dim; ++k) row.push_back(value.velocity[k]);
    }
  }
  for (const auto& s : sections_.sample(mesh)) {
    row.push_back(s.water_discharge);
    row.push_back(s.water_area);
    row.push_back(s.water_max_level);
    row.push_back(s.water_mean_level);
    if constexpr (Dim == 3) row.push_back(s.wetted_width);
    row.push_back(s.slide_discharge);
    row.push_back(s.slide_area);
  }
  if constexpr (Dim == 3) {
    if (envelopes_) envelopes_->accumulate(mesh, time);
  } else {
    (void)time;
  }
  return row;
}

template class RunMonitors<2>;
template class RunMonitors<3>;

}  // namespace slidewave::solver::monitors
