// From the case to the plain structs of solver/monitors: the CLI's `run` calls these (it
// has GDAL; the solver does not), `validate` and `run` call check_monitor_inputs before
// any long work.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/case_config.hpp"
#include "formats/errors.hpp"
#include "formats/georef.hpp"
#include "solver/mesh/particle_mesh.hpp"
#include "solver/monitors/monitor_spec.hpp"

namespace slidewave::postproc {

// The output raster of the maps: resolution [output].raster_resolution (0: the DEM's cell
// size), corners on DEM cell corners, covering the AOI (the whole DEM without one), in
// local coordinates; bed = the DEM, lowered to the failure surface where it is below.
solver::monitors::OutputGrid make_output_grid(const formats::CaseConfig& config, const formats::Georef& georef);

// Sections of the case as CRS polylines: `line`, or the line features of `file`/`layer`.
// A file whose CRS differs from `crs_wkt` (when given) is an error.
struct ResolvedSection {
  std::string name;
  std::vector<std::array<double, 2>> line;  // CRS (or local for lab cases) coordinates
  std::optional<double> min_level{};        // the case's sections.NAME.min_level
};
std::vector<ResolvedSection> resolve_sections(const formats::CaseConfig& config, const std::string& crs_wkt,
                                              std::vector<formats::Diagnostic>& problems);

// Material roles by material index, from the material table of the mesh: a newtonian
// material is water, the yield-stress and frictional ones are slide.
std::vector<solver::monitors::MaterialRole> material_roles(const formats::CaseConfig& config,
                                                           const std::vector<std::string>& material_names);

// Everything the solver monitors need, in local coordinates. `georef` is absent for lab
// cases (their coordinates are already local) and then there are no maps. Throws
// formats::InputError with every problem of check_monitor_inputs (exit 3 before the run).
solver::monitors::MonitorSpec make_monitor_spec(const formats::CaseConfig& config,
                                                const std::vector<std::string>& material_names,
                                                const std::optional<formats::Georef>& georef, int dimension);

// Bad monitor input, every problem at once (empty: all good): a section outside the domain
// (a vertex outside the AOI or the DEM), a probe outside the domain or below the terrain,
// a section file in a CRS other than the case's (the DEM's). Reads the DEM, not the
// georeference, so `validate` can call it before `prep`; `georef` (when present) gives the CRS.
std::vector<formats::Diagnostic> check_monitor_inputs(const formats::CaseConfig& config,
                                                      const std::optional<formats::Georef>& georef);

// build/ is prep's output for this case: the AOI of prep's georeference (read from
// `georef_path`) is the case's terrain.aoi. A case edited since prep would otherwise run, or
// map, the old area without a word (make reruns prep; a stage run by hand does not).
std::vector<formats::Diagnostic> check_prep_matches_case(const formats::CaseConfig& config, const formats::Georef& georef,
                                                         const std::filesystem::path& georef_path);

// Lab cases have no DEM: their domain is the mesh. Probes and section points (local
// coordinates, as in `spec`) outside the bounding box of the initial point cloud are
// refused, naming the case file and key (run calls this once the mesh is read).
template <int Dim>
std::vector<formats::Diagnostic> check_monitors_in_mesh(const formats::CaseConfig& config,
                                                        const solver::monitors::MonitorSpec& spec,
                                                        const solver::ParticleMesh<Dim>& mesh);

}  // namespace slidewave::postproc
