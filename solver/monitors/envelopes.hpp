// The map envelopes of a 3D run, accumulated every step on the output raster (like
// GeoClaw's fgmax grids): the runup of the reference paper (Sec. 4.8) is "the envelope of
// the maximum positions reached by water at each computational step", so maxima cannot be
// taken from sparse snapshots.
//
// How a cell sees the flow: the vertical line through the cell centre is intersected with
// every water (and slide) element of the current mesh (simplex_geometry.hpp). The water
// column of the cell spans from the lowest to the highest water point on that line:
//   water-surface elevation  eta = top of the water column,
//   water depth              h   = top - bottom of the water column (water resting on the
//                                  slide is measured from the slide surface, not the bed),
//   speed                    the largest |v| interpolated where the line enters and leaves
//                            water elements (the free-surface velocity at the top),
//   slide thickness          top - bottom of the slide column.
// Isolated nodes (spray flying ballistically) belong to no element and are not seen, so a
// droplet does not make a cell wet.
#pragma once

#include <vector>

#include "solver/mesh/particle_mesh.hpp"
#include "solver/monitors/monitor_spec.hpp"

namespace slidewave::solver::monitors {

// The accumulated maps, one value per cell of the OutputGrid (row-major, north-up).
// NaN where a quantity never took a value (never wet, never reached by the slide).
struct EnvelopeMaps {
  OutputGrid grid;
  double wet_threshold = 0.0;
  double last_time = 0.0;                     // time of the last accumulated state (s)
  std::vector<double> eta_max;                // max water-surface elevation (m a.s.l.)
  std::vector<double> h_max;                  // max water depth (m)
  std::vector<double> speed_max;              // max water speed (m/s)
  std::vector<double> arrival_time;           // first time h > wet_threshold (s)
  std::vector<double> time_of_h_max;          // time when h_max was reached (s)
  std::vector<double> initial_h;              // water depth of the initial state (m; 0 dry)
  std::vector<double> slide_h_max;            // max slide thickness (m)
  std::vector<double> slide_h_initial;        // slide thickness of the initial state (m)
  std::vector<double> slide_h_final;          // slide thickness of the last state: the deposit (m)
};

// Everything an accumulator carries from one step to the next: what a checkpoint saves so
// that a restarted run accumulates exactly as an uninterrupted one (solver/checkpoint).
struct EnvelopeState {
  EnvelopeMaps maps;
  bool initial_state_seen = false;
};

class EnvelopeAccumulator {
 public:
  EnvelopeAccumulator(OutputGrid grid, std::vector<MaterialRole> roles, double wet_threshold);

  // Adds the state of `mesh` at `time`. Call it once on the initial state (it defines the
  // initial lake and slide) and after every step.
  void accumulate(const ParticleMesh<3>& mesh, double time);

  const EnvelopeMaps& maps() const { return maps_; }

  // Restart: the accumulated state, and back. restore() throws std::invalid_argument when
  // the state's grid is not this accumulator's (another case, another raster resolution).
  EnvelopeState state() const { return {maps_, initial_state_seen_}; }
  void restore(const EnvelopeState& state);

 private:
  void sample_columns(const ParticleMesh<3>& mesh);
  void update_envelopes(double time);

  EnvelopeMaps maps_;
  std::vector<MaterialRole> roles_;
  bool initial_state_seen_ = false;
  // Columns of the current state (reset each step).
  std::vector<double> water_top_, water_bottom_, water_speed_, slide_top_, slide_bottom_;
};

}  // namespace slidewave::solver::monitors
