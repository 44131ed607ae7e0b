#include "solver/monitors/envelopes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/monitors/simplex_geometry.hpp"

namespace slidewave::solver::monitors {

namespace {
constexpr double kUnset = kNaN;
double speed_of(const Vec<3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

EnvelopeAccumulator::EnvelopeAccumulator(OutputGrid grid, std::vector<MaterialRole> roles, double wet_threshold)
    : roles_(std::move(roles)) {
  const std::size_t n = grid.cell_count();
  maps_.grid = std::move(grid);
  maps_.wet_threshold = wet_threshold;
  for (auto* map : {&maps_.eta_max, &maps_.h_max, &maps_.speed_max, &maps_.arrival_time, &maps_.time_of_h_max,
                    &maps_.slide_h_max})
    map->assign(n, kUnset);
  for (auto* map : {&maps_.initial_h, &maps_.slide_h_initial, &maps_.slide_h_final}) map->assign(n, 0.0);
  for (auto* column : {&water_top_, &water_bottom_, &water_speed_, &slide_top_, &slide_bottom_})
    column->assign(n, kUnset);
}

void EnvelopeAccumulator::restore(const EnvelopeState& state) {
  const OutputGrid& a = maps_.grid;
  const OutputGrid& b = state.maps.grid;
  if (a.nx != b.nx || a.ny != b.ny || a.west != b.west || a.north != b.north || a.cell_size != b.cell_size)
    throw std::invalid_argument("the saved envelopes are on another output grid than this run's");
  for (const auto* map : {&state.maps.eta_max, &state.maps.h_max, &state.maps.speed_max, &state.maps.arrival_time,
                          &state.maps.time_of_h_max, &state.maps.initial_h, &state.maps.slide_h_max,
                          &state.maps.slide_h_initial, &state.maps.slide_h_final})
    if (map->size() != a.cell_count()) throw std::invalid_argument("the saved envelopes have maps of the wrong size");
  const std::vector<double> bed = maps_.grid.bed;  // the run's own bed, not the saved copy
  maps_ = state.maps;
  maps_.grid.bed = bed;
  initial_state_seen_ = state.initial_state_seen;
}

void EnvelopeAccumulator::accumulate(const ParticleMesh<3>& mesh, double time) {
  sample_columns(mesh);
  update_envelopes(time);
}

// One pass over the elements: each element updates the columns whose centres its
// horizontal footprint covers. With a raster about as fine as the mesh, an element covers
// zero or one cell centre, so the pass costs a few bounding boxes per element.
void EnvelopeAccumulator::sample_columns(const ParticleMesh<3>& mesh) {
  for (auto* column : {&water_top_, &water_bottom_, &water_speed_, &slide_top_, &slide_bottom_})
    std::fill(column->begin(), column->end(), kUnset);
  const OutputGrid& grid = maps_.grid;
  const auto& nodes = mesh.nodes;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const std::int32_t material = mesh.elements.material[e];
    const MaterialRole role =
        (material >= 0 && static_cast<std::size_t>(material) < roles_.size()) ? roles_[material] : MaterialRole::other;
    if (role == MaterialRole::other) continue;
    SimplexPoints<3> x;
    SimplexVectors<3> v;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int a = 0; a < 4; ++a) {
      const auto node = static_cast<std::size_t>(mesh.elements.nodes[e][a]);
      x[a] = nodes.x[node];
      v[a] = nodes.v[node];
      x0 = std::min(x0, x[a][0]); x1 = std::max(x1, x[a][0]);
      y0 = std::min(y0, x[a][1]); y1 = std::max(y1, x[a][1]);
    }
    const auto [i0, i1] = grid.columns_between(x0, x1);
    const auto [j0, j1] = grid.rows_between(y0, y1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const auto span = vertical_span(x, v, {grid.x_centre(i), grid.y_centre(j)});
        if (!span) continue;
        const std::size_t c = grid.index(i, j);
        // fmax/fmin ignore the NaN of an unset column.
        if (role == MaterialRole::water) {
          water_top_[c] = std::fmax(water_top_[c], span->top);
          water_bottom_[c] = std::fmin(water_bottom_[c], span->bottom);
          water_speed_[c] = std::fmax(water_speed_[c], std::max(speed_of(span->v_top), speed_of(span->v_bottom)));
        } else {
          slide_top_[c] = std::fmax(slide_top_[c], span->top);
          slide_bottom_[c] = std::fmin(slide_bottom_[c], span->bottom);
        }
      }
    }
  }
}

void EnvelopeAccumulator::update_envelopes(double time) {
  const double wet = maps_.wet_threshold;
  for (std::size_t c = 0; c < maps_.grid.cell_count(); ++c) {
    const double h = std::isnan(water_top_[c]) ? 0.0 : water_top_[c] - water_bottom_[c];
    const double slide_h = std::isnan(slide_top_[c]) ? 0.0 : slide_top_[c] - slide_bottom_[c];
    if (!initial_state_seen_) {
      maps_.initial_h[c] = h;
      maps_.slide_h_initial[c] = slide_h;
    }
    if (h > wet) {
      maps_.eta_max[c] = std::fmax(maps_.eta_max[c], water_top_[c]);
      if (std::isnan(maps_.h_max[c]) || h > maps_.h_max[c]) {
        maps_.h_max[c] = h;
        maps_.time_of_h_max[c] = time;
      }
      maps_.speed_max[c] = std::fmax(maps_.speed_max[c], water_speed_[c]);
      if (std::isnan(maps_.arrival_time[c])) maps_.arrival_time[c] = time;
    }
    if (slide_h > wet) maps_.slide_h_max[c] = std::fmax(maps_.slide_h_max[c], slide_h);
    maps_.slide_h_final[c] = slide_h;
  }
  initial_state_seen_ = true;
  maps_.last_time = time;
}

}  // namespace slidewave::solver::monitors
