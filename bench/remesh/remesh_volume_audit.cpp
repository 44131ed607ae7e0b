// Where does the volume of a PFEM run change: in the remesh, or in the scheme's step?
//
// Runs the Martin & Moyce dam break (the column a x 2a in a 5a tank, a / h cells across; with
// --dim 3 the tank of tests/validation/dambreak/test_dambreak_3d, a wide with free-slip side
// walls, on a lattice) with a remesher that measures, at every step, the volume of the previous mesh with the
// nodes where the step moved them (before the remesh) and of the new mesh over the same
// nodes (after): their difference is the remesh's own change. The rest of a step's change
// is the scheme's. The elements that the remesh created or dropped are classified by their
// nodes (rigid count, of which on a free-slip side wall in 3D, and fluid nodes on the
// previous free surface), so the sources of volume show up by kind. With --two-materials the lower half of the column is a second material
// (with water's properties: only the remesher's material rule differs), and the volume of
// each material is audited the same way.
//
//   remesh_volume_audit [--dim 2|3] [--cells N] [--end-T T] [--dt S] [--alpha A]
//                       [--two-materials] [--no-manage] [--steps]   (one line per step)
//                       [--no-initial-target]  (the first remesh without RemeshSettings::initial_volume)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "solver/mesh/measures.hpp"
#include "solver/remesh/remesh.hpp"
#include "solver/time/pfem_simulation.hpp"
#include "tests/unit/solver/column_meshes.hpp"
#include "tests/validation/dambreak/dambreak_tank.hpp"

namespace {

using namespace slidewave::solver;

struct Options {
  int dim = 2;
  double cells = 10;
  double dt = 1.0e-3;
  double end_T = 2.6;
  double alpha = RemeshSettings{}.alpha;
  bool two_materials = false;
  bool manage = true;
  bool per_step = false;
  bool no_initial_target = false;
};

// An element by the positions of its nodes (sorted): nodes keep their exact positions
// through a remesh, while their numbers change when nodes are removed or inserted.
template <int Dim>
using Key = std::array<std::array<double, Dim>, Dim + 1>;

template <int Dim>
Key<Dim> key_of(const ParticleMesh<Dim>& mesh, std::size_t e) {
  Key<Dim> k{};
  for (int a = 0; a <= Dim; ++a) k[static_cast<std::size_t>(a)] = mesh.nodes.x[static_cast<std::size_t>(mesh.elements.nodes[e][a])];
  std::sort(k.begin(), k.end());
  return k;
}

// Kind of an element by its nodes: rigid nodes r (0..Dim; Dim + 1 = a kept wall wedge), of
// which s on a free-slip wall (the 3D side walls), and fluid nodes flagged free surface by
// the previous remesh f.
template <int Dim>
std::string kind_of(const ParticleMesh<Dim>& mesh, std::size_t e, const std::vector<std::uint8_t>& old_free_surface) {
  int rigid = 0, slip = 0, free = 0;
  for (const auto i : mesh.elements.nodes[e]) {
    const auto n = static_cast<std::size_t>(i);
    if (mesh.nodes.kind[n] != NodeKind::fluid) ++rigid;
    else if (n < old_free_surface.size() && old_free_surface[n]) ++free;
    if (mesh.nodes.kind[n] == NodeKind::rigid_slip) ++slip;
  }
  return "rigid " + std::to_string(rigid) + (slip > 0 ? " (slip " + std::to_string(slip) + ")" : "") + " surface " +
         std::to_string(free);
}

// Flat slivers of a mesh (solver::is_flat_sliver, geometry.hpp), by how many of
// their faces are boundary faces (0: interior; 2 or more: dropping one moves no node onto
// the boundary), and the lowest quality of any element.
struct SliverCensus {
  std::size_t slivers = 0;
  std::array<std::size_t, 5> by_exposed_faces{};
  std::size_t with_free_surface_node = 0;
  double min_quality = 1.0;
};

template <int Dim>
SliverCensus sliver_census(const ParticleMesh<Dim>& mesh) {
  SliverCensus census;
  std::vector<int> exposed(mesh.elements.size(), 0);
  for (const auto e : mesh.boundary.element) ++exposed[static_cast<std::size_t>(e)];
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    std::array<Vec<Dim>, Dim + 1> p{};
    bool surface = false;
    for (int k = 0; k <= Dim; ++k) {
      const auto i = static_cast<std::size_t>(mesh.elements.nodes[e][static_cast<std::size_t>(k)]);
      p[static_cast<std::size_t>(k)] = mesh.nodes.x[i];
      surface = surface || mesh.nodes.free_surface[i];
    }
    census.min_quality = std::min(census.min_quality, simplex_quality<Dim>(p));
    if (!is_flat_sliver<Dim>(p)) continue;
    ++census.slivers;
    ++census.by_exposed_faces[static_cast<std::size_t>(std::min(exposed[e], 4))];
    census.with_free_surface_node += surface ? 1 : 0;
  }
  return census;
}

struct Audit {
  std::vector<double> remesh_change;   // per remesh, relative to the initial total volume
  std::vector<double> scheme_change;   // per step
  std::vector<std::vector<double>> remesh_change_material;  // [material][remesh]
  std::map<std::string, double> gained, lost;  // volume of created / dropped elements by kind
  double volume0 = 0.0;
};

double relative_stats(const std::vector<double>& v, double& mean_abs, double& max_abs) {
  double sum = 0.0;
  mean_abs = max_abs = 0.0;
  for (double x : v) {
    sum += x;
    mean_abs += std::abs(x);
    max_abs = std::max(max_abs, std::abs(x));
  }
  if (!v.empty()) mean_abs /= static_cast<double>(v.size());
  return sum;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    const auto next = [&] { return k + 1 < argc ? std::stod(argv[++k]) : 0.0; };
    if (arg == "--dim") o.dim = static_cast<int>(next());
    else if (arg == "--cells") o.cells = next();
    else if (arg == "--dt") o.dt = next();
    else if (arg == "--end-T") o.end_T = next();
    else if (arg == "--alpha") o.alpha = next();
    else if (arg == "--two-materials") o.two_materials = true;
    else if (arg == "--no-manage") o.manage = false;
    else if (arg == "--steps") o.per_step = true;
    else if (arg == "--no-initial-target") o.no_initial_target = true;
    else {
      std::fprintf(stderr, "unknown option %s\n", arg.c_str());
      std::exit(3);
    }
  }
  if (o.dim != 2 && o.dim != 3) {
    std::fprintf(stderr, "--dim must be 2 or 3\n");
    std::exit(3);
  }
  return o;
}

// The lower half of the column becomes material 1. Nodes on the interface row go to the
// first material listed, as slidewave prep's mesh reader does ("the first part wins"):
// here material 1, the slide below the water.
template <int Dim>
void split_materials(ParticleMesh<Dim>& mesh, double a) {
  mesh.material_names = {"water", "slide"};
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes.kind[i] == NodeKind::fluid && mesh.nodes.x[i][Dim - 1] <= a + 1e-12) mesh.nodes.material[i] = 1;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    double z = 0.0;
    for (const auto i : mesh.elements.nodes[e]) z += mesh.nodes.x[static_cast<std::size_t>(i)][Dim - 1] / (Dim + 1);
    mesh.elements.material[e] = z < a ? 1 : 0;
  }
}

// 2D: the structured column of tests/unit (elements given); 3D: test_dambreak_3d's tank
// (nodes only, the first remesh connects them).
template <int Dim>
ParticleMesh<Dim> initial_mesh(double a, double cells) {
  if constexpr (Dim == 2) {
    slidewave::solver::testing::ColumnSpec column;
    column.width = a;
    column.height = 2.0 * a;
    column.spacing = a / cells;
    column.right_wall = false;
    column.tank_length = 5.0 * a;
    column.wall_height = 3.0 * a;
    column.wall_kind = NodeKind::rigid_noslip;
    return slidewave::solver::testing::make_column_2d(column);
  } else {
    slidewave::solver::testing::DamBreakTank tank;
    tank.width = tank.depth = a;
    tank.height = 2.0 * a;
    tank.spacing = a / cells;
    tank.tank_length = 5.0 * a;
    tank.wall_height = 2.5 * a;
    return slidewave::solver::testing::make_dambreak_tank<3>(tank);
  }
}

template <int Dim>
int audit_run(const Options& options) {
  const double a = 0.05715;
  auto mesh = initial_mesh<Dim>(a, options.cells);
  auto table = slidewave::solver::testing::water_table();
  if (options.two_materials) {
    split_materials(mesh, a);
    auto slide = table.materials[0];
    slide.name = "slide";
    table.materials.push_back(slide);
  }
  const std::size_t materials = table.materials.size();

  SchemeSettings<Dim> scheme;
  scheme.gravity[Dim - 1] = -9.81;
  TimeSettings time;
  const double time_scale = std::sqrt(2.0 * 9.81 / a);
  time.end_time = options.end_T / time_scale;
  time.dt = options.dt;
  RemeshSettings settings;
  settings.alpha = options.alpha;
  settings.manage_nodes = options.manage;
  // The first remesh's target: the initial elements' volume, or the column's (nodes only).
  settings.initial_volume = measure_per_material(mesh);
  if (mesh.elements.size() == 0) settings.initial_volume = {2.0 * a * a * (Dim == 3 ? a : 1.0)};
  if (options.no_initial_target) settings.initial_volume.clear();

  Audit audit;
  audit.volume0 = 2.0 * a * a * (Dim == 3 ? a : 1.0);
  audit.remesh_change_material.assign(materials, {});
  std::vector<double> after_remesh(materials, 0.0);
  std::vector<double> initial_material = measure_per_material(mesh);
  RemeshStats last;
  SliverCensus census;

  const auto remesher = [&](ParticleMesh<Dim>& m) {
    const auto before = measure_per_material(m);
    std::map<Key<Dim>, int> old_elements;
    for (std::size_t e = 0; e < m.elements.size(); ++e) old_elements[key_of(m, e)] = 1;
    std::map<std::array<double, Dim>, std::uint8_t> old_surface_at;
    for (std::size_t i = 0; i < m.nodes.size(); ++i) old_surface_at[m.nodes.x[i]] = m.nodes.free_surface[i];
    auto old = m;  // for the dropped elements' kinds
    // The rebuild's elements before the volume correction moves the surface nodes (which
    // would make every surface element look new): the same remesh without the correction,
    // on a copy (deterministic: the same elements).
    auto rebuilt = m;
    RemeshSettings uncorrected = settings;
    uncorrected.conserve_volume = false;
    remesh<Dim>(rebuilt, uncorrected);
    last = remesh<Dim>(m, settings);
    census = sliver_census(m);
    const auto after = measure_per_material(m);
    double total_before = 0.0, total_after = 0.0;
    for (std::size_t k = 0; k < materials; ++k) {
      total_before += before[k];
      total_after += after[k];
      audit.remesh_change_material[k].push_back((after[k] - before[k]) / audit.volume0);
      after_remesh[k] = after[k];
    }
    audit.remesh_change.push_back((total_after - total_before) / audit.volume0);
    // Created elements, and the old ones that are gone (not at a first remesh from nodes alone).
    if (old.elements.size() == 0) return;
    std::vector<std::uint8_t> surface_new(rebuilt.nodes.size(), 0);
    for (std::size_t i = 0; i < rebuilt.nodes.size(); ++i) {
      const auto it = old_surface_at.find(rebuilt.nodes.x[i]);
      surface_new[i] = it != old_surface_at.end() ? it->second : 0;
    }
    std::map<Key<Dim>, int> new_elements;
    for (std::size_t e = 0; e < rebuilt.elements.size(); ++e) {
      const auto k = key_of(rebuilt, e);
      new_elements[k] = 1;
      if (!old_elements.count(k)) audit.gained[kind_of(rebuilt, e, surface_new)] += element_measure(rebuilt, e) / audit.volume0;
    }
    for (std::size_t e = 0; e < old.elements.size(); ++e)
      if (!new_elements.count(key_of(old, e))) audit.lost[kind_of(old, e, old.nodes.free_surface)] += element_measure(old, e) / audit.volume0;
  };

  PfemSimulation<Dim> simulation(std::move(mesh), table, scheme, time, remesher);
  simulation.run([&](const StepReport& report, const ParticleMesh<Dim>&) {
    double total = 0.0, total_after = 0.0;
    for (std::size_t k = 0; k < materials; ++k) {
      total += report.volume_per_material[k];
      total_after += after_remesh[k];
    }
    audit.scheme_change.push_back((total - total_after) / audit.volume0);
    if (options.per_step) {
      std::printf("step %ld T %.3f dV %+.4f remesh %+.2e scheme %+.2e", report.step, report.time * time_scale,
                  (total - audit.volume0) / audit.volume0, audit.remesh_change.back(), audit.scheme_change.back());
      if (materials > 1)
        for (std::size_t k = 0; k < materials; ++k)
          std::printf(" m%zu %+.4f", k, (report.volume_per_material[k] - initial_material[k]) / initial_material[k]);
      std::printf(" removed %zu inserted %zu isolated %zu rebuilt %+.2e corrected %+.2e max offset %.2f h\n", last.nodes_removed,
                  last.nodes_inserted, last.isolated_nodes, (last.volume_rebuilt - last.volume_before) / audit.volume0,
                  (last.volume_after - last.volume_rebuilt) / audit.volume0, last.max_surface_offset);
      std::printf("      slivers %zu (exposed faces 0/1/2/3+: %zu/%zu/%zu/%zu, with a surface node %zu) min quality %.2e\n",
                  census.slivers, census.by_exposed_faces[0], census.by_exposed_faces[1], census.by_exposed_faces[2],
                  census.by_exposed_faces[3] + census.by_exposed_faces[4], census.with_free_surface_node, census.min_quality);
    }
    return true;
  });

  double mean_abs = 0.0, max_abs = 0.0;
  const double remesh_sum = relative_stats(audit.remesh_change, mean_abs, max_abs);
  std::printf("remeshes %zu: total change %+.4f of V0, mean |dV| %.2e, max |dV| %.2e per remesh\n", audit.remesh_change.size(),
              remesh_sum, mean_abs, max_abs);
  const double scheme_sum = relative_stats(audit.scheme_change, mean_abs, max_abs);
  std::printf("scheme steps %zu: total change %+.4f of V0, mean |dV| %.2e, max |dV| %.2e per step\n", audit.scheme_change.size(),
              scheme_sum, mean_abs, max_abs);
  for (std::size_t k = 0; k < materials && materials > 1; ++k) {
    const double sum = relative_stats(audit.remesh_change_material[k], mean_abs, max_abs);
    const auto final_volume = simulation.volume_per_material();
    std::printf("material %zu: remesh total %+.4f of V0, max |dV| %.2e per remesh; final volume %+.4f of its initial\n", k, sum,
                max_abs, (final_volume[k] - initial_material[k]) / initial_material[k]);
  }
  std::printf("created elements by kind (sum of volume / V0):\n");
  for (const auto& [kind, v] : audit.gained) std::printf("  %-20s +%.4f  (dropped %.4f, net %+.4f)\n", kind.c_str(), v, audit.lost[kind], v - audit.lost[kind]);
  for (const auto& [kind, v] : audit.lost)
    if (!audit.gained.count(kind)) std::printf("  %-20s +0       (dropped %.4f)\n", kind.c_str(), v);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  return options.dim == 3 ? audit_run<3>(options) : audit_run<2>(options);
}
