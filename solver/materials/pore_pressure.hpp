// Pore-fluid pressure of a submerged permeable slide (option of the frictional law).
//
// The reference paper's frictional law (Eq. 10-11) is mono-phase: p is the slide's total
// pressure, with no effective stress (paper Sec. 2.2). Under water that is the weight of the
// water column over the slide plus the slide's own weight, where a permeable granular mass
// (Fritz's gravel) carries only its buoyant weight on its grain contacts. A frictional material
// with `pore_fluid = "NAME"` (docs/case-file.md) takes the friction of Eq. 10 on the
// effective pressure p - p_w instead (max(0, .): no friction in tension), with p_w this
// hydrostatic estimate of the pore fluid's pressure at the element's centroid:
//
//   p_w = p_top + rho_f |g| (z_top - z_c)
//
// z the height against gravity, (z_top, p_top) the highest node of the slide's interface with
// the pore fluid (a slide node of an element that also has a node of the pore fluid) in the
// column over the centroid (horizontal distance below that node's h, the target spacing; at
// or above the centroid): the pressure the fluid puts on the slide's top, carried down through
// the pores at the fluid's density. No such node over the centroid: p_w = 0, the total
// pressure. That is the slide in air, in a cavity the impact opened, and also the interface
// layer, the mixed elements whose centroid lies above the slide's interface nodes (two slide
// nodes and one fluid node): their pressure is the water's, and the hydrostatic p_w taken off
// it leaves them no strength, so that the flow strips them off the slide (measured on
// cases/fritz-2d at h = 2 cm: 40% of the gravel carried 2-4 m down the flume in the wave,
// README.md); they keep the friction of the contact on the total pressure. Under hydrostatic
// water the effective pressure of the slide's elements below is then
// (rho_s - rho_f) |g| (z_top - z_c), the buoyant weight of the slide above; the water's own
// pressure field, not a still-water level, gives p_top, so a wave over the slide or water that
// has drained away count as they are. The interface nodes sit one layer below the true
// interface at most, so p_w errs by rho_f g h / 2 or less.
#pragma once

#include "solver/materials/material.hpp"
#include "solver/mesh/particle_mesh.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace slidewave::solver {

// What pore_pressures builds on every call, kept by the caller between calls so that a
// momentum assembly reuses its storage instead of allocating a column index each time.
template <int Dim>
struct PorePressureWorkspace {
  using Cell = std::array<long, Dim - 1>;  // a column's cell in the horizontal plane
  std::vector<std::uint8_t> wet;           // per node: on the slide's interface with its pore fluid
  // (cell, node) of the wet nodes, sorted: the nodes of a cell in node order (deterministic ties).
  std::vector<std::pair<Cell, std::int32_t>> columns;

  void release() {
    std::vector<std::uint8_t>().swap(wet);
    std::vector<std::pair<Cell, std::int32_t>>().swap(columns);
  }
};

// p_w of every element (0 for elements of materials without a pore fluid), from the nodal
// pressures of the mesh: out has mesh.elements.size() entries.
template <int Dim>
void pore_pressures(const ParticleMesh<Dim>& mesh, const MaterialTable& table, const Vec<Dim>& gravity,
                    PorePressureWorkspace<Dim>& work, std::vector<double>& out);

// The same with a workspace of its own (one-off callers: tests, tools).
template <int Dim>
void pore_pressures(const ParticleMesh<Dim>& mesh, const MaterialTable& table, const Vec<Dim>& gravity,
                    std::vector<double>& out) {
  PorePressureWorkspace<Dim> work;
  pore_pressures<Dim>(mesh, table, gravity, work, out);
}

// Whether any material of the table has a pore fluid (the estimate is skipped otherwise).
bool has_pore_fluid(const MaterialTable& table);

}  // namespace slidewave::solver
