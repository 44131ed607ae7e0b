// The case file (case.toml) as typed structures, one per section of DESIGN.md.
// This header is the contract between the case-file reader (formats/case_file.*) and the
// stages (prep, run, post): the stages read these structs, never TOML.
// All quantities are SI; angles in degrees; elevations in metres above the DEM datum;
// paths are already resolved against the case file's folder.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace slidewave::formats {

struct CaseSection {
  std::string name;
  std::string description;
};

struct TerrainSection {
  std::filesystem::path dem;
  std::optional<std::filesystem::path> failure_surface;  // elevations of the sliding surface
  std::optional<std::filesystem::path> slide_thickness;  // or a thickness raster instead
  std::array<double, 4> aoi{};                           // xmin, ymin, xmax, ymax in CRS units
};

struct ReservoirSection {
  double level = 0.0;               // m a.s.l.
  std::array<double, 2> seed{};     // a point in the lake (CRS units)
};

struct DamSection {
  std::filesystem::path footprint;  // polygon, any OGR vector
  double crest = 0.0;               // m a.s.l.
};

struct GeometrySection {
  std::filesystem::path geo;        // gmsh .geo (lab cases, instead of [terrain])
  int dimension = 2;                // 2 or 3
};

struct MeshSection {
  double size = 0.0;                       // default element size (m)
  std::map<std::string, double> part_size; // landslide, water, terrain, ... (m)
  double growth = 1.3;                     // size ratio between neighbouring elements
};

enum class MaterialModel { newtonian, bingham, frictional_viscoplastic };

struct MaterialSection {
  std::string name;
  MaterialModel model = MaterialModel::newtonian;
  double density = 1000.0;                      // kg/m3
  double viscosity = 1.0e-3;                    // Pa s (plastic viscosity for yield materials)
  double bulk_modulus = 2.1e9;                  // Pa
  double yield_stress = 0.0;                    // Pa (bingham)
  double cohesion = 0.0;                        // Pa (frictional_viscoplastic)
  double friction_angle = 0.0;                  // deg (frictional_viscoplastic)
  std::optional<double> basal_friction_angle;   // deg, on `basal` (or any rigid) boundary
  std::optional<double> basal_cohesion;         // Pa, on the same boundary
  std::string basal_layer = "element";          // where the basal strength acts: "element" or "plane"
  std::optional<std::string> pore_fluid;        // frictional: the newtonian material in its pores (effective pressure)
  double regularization = 1000.0;               // Papanastasiou m (s)
};

struct PartSection {
  std::string group;                            // physical group name in mesh.msh
  std::string material;                         // key of CaseConfig::materials
  std::array<double, 3> initial_velocity{};     // m/s (z ignored in 2D)
};

struct SolverSection {
  double end_time = 1.0;            // s
  double dt = 1.0e-3;               // s, initial and maximum step
  double dt_min = 1.0e-6;           // s, below this a cut-back gives up
  double cfl = 0.5;                 // node displacement per step / local mesh size
  double alpha = 1.3;               // alpha-shape parameter (times the mean element size)
  double wall_contact_distance = 0; // wetting of dry walls (times the wall node's h); 0: off
  double wall_touch_distance = 0;   // new wall cells outside the previous domain need this touch (times h); 0: off
  // Target of the remesher's volume correction: "previous" (the mesh of the previous step: the
  // scheme's own volume error stays) or "initial" (each material's volume at t = 0 minus what
  // left the domain: the scheme's error is given back too). solver/remesh/remesh.hpp.
  std::string volume_reference = "previous";
  // Momentum through the remesh (solver/time/remesh_momentum.hpp): "slides" (the lumped mass a
  // remesh hands from node to node carries its velocity, for the frictional materials: their
  // momentum conserved locally, their kinetic energy not increased; session 6's global restore
  // of their momentum had this name), "local" (the same for every material) or "off" (the
  // velocities as the remesh leaves them). Off by default, by measurement: "local" cost the
  // Vajont demo its runup row and fritz-2d its P4 row (the remap's mixing damps water waves).
  std::string remesh_momentum = "off";
  double velocity_tolerance = 1.0e-4;
  double pressure_tolerance = 1.0e-4;
  int max_iterations = 10;
  int max_cutbacks = 12;            // halvings of dt for one step before the run gives up
  int threads = 0;                  // 0: all cores
  std::array<double, 3> gravity{0.0, 0.0, -9.81};  // 2D cases use (0, -9.81)
  // Linear solvers of the momentum (K) and pressure (H) systems: cholmod, cg_jacobi, cg_ic or
  // cg_amg (solver/linalg/linear_solver.hpp; docs/case-file.md says when each pays). K's
  // default is cholmod in 2D and cg_jacobi in 3D (read_solver): in 3D the factor of K grows
  // faster than the nodes (15 kB per node at 11k), Jacobi-CG needs 4 iterations per solve
  // there (bench/solver/README.md).
  std::string momentum_solver = "cholmod";
  std::string pressure_solver = "cholmod";
};

// The names [solver] momentum_solver and pressure_solver accept.
inline const std::vector<std::string>& linear_solver_names() {
  static const std::vector<std::string> names{"cholmod", "cg_jacobi", "cg_ic", "cg_amg", "auto"};
  return names;
}

struct OutputSection {
  double snapshot_interval = 0.1;   // s
  double raster_resolution = 0.0;   // m; 0: the DEM's cell size
  double wet_threshold = 0.01;      // m
  // s of simulated time between two run/checkpoint.h5; 0: none on the way (a checkpoint is
  // still written at the end, on SIGINT/SIGTERM and when the run diverges).
  double checkpoint_interval = 0.0;
};

struct ProbeSection {
  std::string name;
  double x = 0.0, y = 0.0;
  std::optional<double> z;          // absent: a surface gauge at (x, y)
};

struct SectionLine {
  std::string name;
  std::vector<std::array<double, 2>> line;  // at least two points (CRS units); empty if `file`
  std::optional<std::filesystem::path> file;  // or a line feature of an OGR vector file
  std::string layer;                          // layer of `file` ("" : its first layer)
  std::optional<double> min_level{};          // m a.s.l. (lab: m): only the curtain above counts
};

struct CaseConfig {
  std::filesystem::path case_file;  // absolute path of case.toml
  std::filesystem::path case_dir;   // its folder: build/, run/, out/ live here
  CaseSection info;
  std::optional<TerrainSection> terrain;
  std::optional<ReservoirSection> reservoir;
  std::optional<DamSection> dam;
  std::optional<GeometrySection> geometry;
  MeshSection mesh;
  std::map<std::string, MaterialSection> materials;
  std::vector<PartSection> parts;
  SolverSection solver;
  OutputSection output;
  std::vector<ProbeSection> probes;
  std::vector<SectionLine> sections;
};

}  // namespace slidewave::formats
