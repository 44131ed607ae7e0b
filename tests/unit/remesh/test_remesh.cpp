#include "solver/remesh/remesh.hpp"
#include "column_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <random>
#include <set>

#include "solver/mesh/geometry.hpp"
#include "solver/mesh/measures.hpp"

namespace slidewave {
namespace {

using solver::NodeKind;
using solver::ParticleMesh;
using solver::Vec;

// Appends a node with every Nodes field filled.
template <int Dim>
void add_node(ParticleMesh<Dim>& mesh, const Vec<Dim>& x, NodeKind kind, double h, Vec<Dim> v = {}, double p = 0.0) {
  solver::NodeValues<Dim> node;
  node.x = x;
  node.v = v;
  node.p = p;
  node.kind = kind;
  node.group = kind == NodeKind::fluid ? solver::BoundaryGroup::none : solver::BoundaryGroup::wall;
  node.material = kind == NodeKind::fluid ? 0 : -1;
  node.h = h;
  mesh.nodes.push_back(node);
}

template <int Dim>
ParticleMesh<Dim> empty_mesh() {
  ParticleMesh<Dim> mesh;
  mesh.material_names = {"water", "slide"};
  return mesh;
}

// Fluid lattice of spacing `spacing` on [origin, origin + count * spacing] in each direction.
template <int Dim>
void add_lattice(ParticleMesh<Dim>& mesh, Vec<Dim> origin, std::array<int, Dim> count, double spacing, double h) {
  std::array<int, Dim> i{};
  while (true) {
    Vec<Dim> x = origin;
    for (int d = 0; d < Dim; ++d) x[d] += i[d] * spacing;
    add_node<Dim>(mesh, x, NodeKind::fluid, h);
    int d = 0;
    while (d < Dim && ++i[d] > count[d]) i[d++] = 0;
    if (d == Dim) break;
  }
}

solver::RemeshSettings filter_only(double alpha = 1.3) {
  solver::RemeshSettings s;
  s.alpha = alpha;
  s.manage_nodes = false;
  return s;
}

TEST(Remesh, SquareColumnLatticeGivesTheExactArea) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1;
  add_lattice<2>(mesh, {0, 0}, {10, 20}, h, h);  // a 1 m x 2 m column
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_NEAR(solver::total_measure(mesh), 1.0 * 2.0, 1e-12);
  EXPECT_EQ(stats.elements, 2u * 10u * 20u);
  EXPECT_EQ(stats.dropped_alpha, 0u);
  EXPECT_EQ(mesh.boundary.size(), 2u * (10u + 20u));  // the perimeter, in edges of length h
  for (const auto& element : mesh.elements.nodes) {
    std::array<Vec<2>, 3> p{};
    for (int k = 0; k < 3; ++k) p[k] = mesh.nodes.x[element[k]];
    EXPECT_GT(solver::simplex_measure<2>(p), 0.0) << "elements are counter-clockwise";
  }
}

TEST(Remesh, CubeColumnLatticeGivesTheExactVolume) {
  auto mesh = empty_mesh<3>();
  const double h = 0.1;
  add_lattice<3>(mesh, {0, 0, 0}, {6, 6, 12}, h, h);  // a 0.6 x 0.6 x 1.2 m column
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_NEAR(solver::total_measure(mesh), 0.6 * 0.6 * 1.2, 1e-12);
  EXPECT_EQ(stats.dropped_alpha, 0u);
  EXPECT_EQ(stats.isolated_nodes, 0u);
  // The boundary is the surface of the box: its triangles' areas sum to the box's area.
  double area = 0.0;
  for (const auto& f : mesh.boundary.nodes)
    area += 0.5 * solver::norm(solver::cross(solver::sub(mesh.nodes.x[f[1]], mesh.nodes.x[f[0]]),
                                             solver::sub(mesh.nodes.x[f[2]], mesh.nodes.x[f[0]])));
  EXPECT_NEAR(area, 2 * (0.6 * 0.6 + 2 * 0.6 * 1.2), 1e-12);
  // Outward orientation: the divergence theorem with x gives 3 V = sum over faces of x.n dA.
  double flux = 0.0;
  for (const auto& f : mesh.boundary.nodes) {
    const auto& a = mesh.nodes.x[f[0]];
    flux += solver::dot(a, solver::cross(solver::sub(mesh.nodes.x[f[1]], a), solver::sub(mesh.nodes.x[f[2]], a))) / 2.0;
  }
  EXPECT_NEAR(flux, 3.0 * 0.6 * 0.6 * 1.2, 1e-12);
}

// A lattice moved by one step: its nodes are nearly co-spherical, and Delaunay makes flat
// slivers (solver/mesh/geometry.hpp, is_flat_sliver) by the hundred, as on the 3D dam break
// after the first step (76 in a 1.5k-node column). Measured before the remesher handled them
// (remesh.hpp, "Slivers"): 16 of them lay in the free surface (two or more boundary faces),
// and the volume correction, which may not turn an element over, could move almost none of
// the surface nodes (49 of 56 held still; the dam break's second remesh gave back 0.5% of
// the 3.1% it had added).
ParticleMesh<3> jittered_lattice_column(double h, double jitter) {
  auto mesh = empty_mesh<3>();
  add_lattice<3>(mesh, {0, 0, 0}, {6, 6, 12}, h, h);  // a 0.6 x 0.6 x 1.2 m column
  solver::remesh(mesh, solver::RemeshSettings{});     // the first remesh builds the mesh
  std::mt19937 random(12345);
  for (auto& x : mesh.nodes.x)
    for (auto& c : x) c += jitter * h * (2.0 * static_cast<double>(random()) / 4294967295.0 - 1.0);
  return mesh;
}

TEST(RemeshSlivers, NoFlatSliverStaysOnTheBoundaryOfAMovedLattice) {
  const double h = 0.1;
  auto mesh = jittered_lattice_column(h, 0.02);
  const auto stats = solver::remesh(mesh, solver::RemeshSettings{});
  EXPECT_GT(stats.dropped_slivers + stats.slivers, 20u) << "the moved lattice makes slivers: the test sees them";
  std::vector<int> exposed(mesh.elements.size(), 0);
  for (const auto e : mesh.boundary.element) ++exposed[static_cast<std::size_t>(e)];
  std::size_t interior_slivers = 0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    std::array<Vec<3>, 4> p{};
    for (int k = 0; k < 4; ++k) p[k] = mesh.nodes.x[mesh.elements.nodes[e][k]];
    if (!solver::is_flat_sliver<3>(p)) continue;
    EXPECT_LT(exposed[e], 2) << "element " << e << ": a flat sliver in the free surface";
    ++interior_slivers;
  }
  EXPECT_EQ(interior_slivers, stats.slivers);
  // The surface was not dented: every boundary node is still one of the lattice's faces.
  for (const auto& face : mesh.boundary.nodes)
    for (const auto i : face) {
      const auto& x = mesh.nodes.x[i];
      const bool on_box = std::abs(x[0]) < 0.05 * h || std::abs(x[1]) < 0.05 * h || std::abs(x[2]) < 0.05 * h ||
                          std::abs(x[0] - 0.6) < 0.05 * h || std::abs(x[1] - 0.6) < 0.05 * h || std::abs(x[2] - 1.2) < 0.05 * h;
      ASSERT_TRUE(on_box) << "node " << i << " became a boundary node inside the column";
    }
}

TEST(RemeshSlivers, TheVolumeCorrectionOfAMovedLatticeReachesItsTarget) {
  const double h = 0.1;
  auto mesh = jittered_lattice_column(h, 0.02);
  const auto stats = solver::remesh(mesh, solver::RemeshSettings{});
  ASSERT_GT(stats.volume_before, 0.0);
  EXPECT_GT(std::abs(stats.volume_rebuilt - stats.volume_before), 1e-6 * stats.volume_before) << "the rebuild changed the volume";
  EXPECT_NEAR(stats.volume_after, stats.volume_before, 1e-9 * stats.volume_before);
  EXPECT_LT(stats.max_surface_offset, solver::RemeshSettings{}.max_surface_offset) << "not stopped by the cap either";
}

TEST(RemeshVolume, TheFirstRemeshOfANodeCloudTakesTheInitialVolume) {
  // A column of fluid nodes standing on a floor and against a wall of rigid nodes that go
  // on above and ahead of it, like the dam-break tank: the alpha shape joins the column's
  // surface to the wall nodes one step above and ahead, which a cloud of nodes alone cannot
  // tell from water (the 3D dam break: +4.1% at its first remesh). With the column's volume
  // as RemeshSettings::initial_volume the first remesh keeps exactly that volume.
  const double h = 0.1;
  auto mesh = empty_mesh<3>();
  add_lattice<3>(mesh, {h, h, h}, {4, 3, 9}, h, h);  // water on [0, 0.5] x [0.1, 0.4] x [0, 1] m
  const auto wall = [&](const Vec<3>& x) { add_node<3>(mesh, x, NodeKind::rigid_noslip, h); };
  for (int i = 0; i <= 10; ++i)
    for (int j = 1; j <= 4; ++j) wall({i * h, j * h, 0.0});  // the floor under the column and 5 h ahead
  for (int j = 1; j <= 4; ++j)
    for (int k = 1; k <= 12; ++k) wall({0.0, j * h, k * h});  // the left wall, 2 h above the column
  const double column = 0.5 * 0.3 * 1.0;  // the floor and the wall bound it
  auto plain = mesh;
  const auto uncorrected = solver::remesh(plain, solver::RemeshSettings{});
  EXPECT_GT(uncorrected.volume_after, column * 1.005) << "the wedges to the walls: what the target corrects";
  solver::RemeshSettings settings;
  settings.initial_volume = {column};
  const auto stats = solver::remesh(mesh, settings);
  EXPECT_NEAR(stats.volume_after, column, 1e-9 * column);
  EXPECT_NEAR(solver::total_measure(mesh), column, 1e-9 * column);
}

TEST(Remesh, ANodeFlyingAwayBecomesIsolated) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1;
  add_lattice<2>(mesh, {0, 0}, {10, 10}, h, h);
  const std::size_t flying = mesh.nodes.size();
  add_node<2>(mesh, {0.5, 1.0 + 5 * h}, NodeKind::fluid, h);  // a drop 5 h above the surface
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_EQ(stats.isolated_nodes, 1u);
  EXPECT_EQ(mesh.nodes.isolated[flying], 1);
  EXPECT_NEAR(solver::total_measure(mesh), 1.0, 1e-12) << "no element reaches out to the drop";
  for (std::size_t i = 0; i < flying; ++i) ASSERT_EQ(mesh.nodes.isolated[i], 0) << i;
}

TEST(Remesh, ElementsBetweenTwoSeparatedBlobsAreRemoved) {
  auto mesh = empty_mesh<3>();
  const double h = 0.1;
  add_lattice<3>(mesh, {0, 0, 0}, {4, 4, 4}, h, h);
  const std::size_t first_blob = mesh.nodes.size();
  add_lattice<3>(mesh, {0.4 + 3 * h, 0.05, 0.1}, {4, 4, 4}, h, h);  // 3 h apart, shifted
  solver::remesh(mesh, filter_only());
  EXPECT_NEAR(solver::total_measure(mesh), 2 * 0.4 * 0.4 * 0.4, 1e-12);
  for (const auto& element : mesh.elements.nodes) {
    const auto in_first = std::count_if(element.begin(), element.end(), [&](int i) { return std::size_t(i) < first_blob; });
    EXPECT_TRUE(in_first == 0 || in_first == 4) << "an element bridges the gap";
  }
}

TEST(Remesh, ElementsOfRigidNodesOnlyAreDropped) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 2; ++j) add_node<2>(mesh, {i * h, j * h}, NodeKind::rigid_noslip, h);  // a thick floor
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_EQ(stats.elements, 0u);
  EXPECT_EQ(stats.dropped_rigid, stats.delaunay_cells);
  EXPECT_EQ(stats.isolated_nodes, 0u) << "rigid nodes never fly";
}

// A column of water against a rigid left wall, on a rigid floor that reaches beyond it.
TEST(Remesh, FreeSurfaceOnTheTopAndFreeSideNotOnTheWalls) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1;
  const int nx = 5, ny = 8;
  for (int i = 0; i <= nx + 4; ++i) add_node<2>(mesh, {i * h, 0}, NodeKind::rigid_noslip, h);  // floor
  for (int j = 1; j <= ny + 2; ++j) add_node<2>(mesh, {0, j * h}, NodeKind::rigid_noslip, h);  // wall
  const std::size_t first_fluid = mesh.nodes.size();
  for (int i = 1; i <= nx; ++i)
    for (int j = 1; j <= ny; ++j) add_node<2>(mesh, {i * h, j * h}, NodeKind::fluid, h);
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_EQ(stats.isolated_nodes, 0u);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const auto& x = mesh.nodes.x[i];
    const bool top = std::abs(x[1] - ny * h) < 1e-9, free_side = std::abs(x[0] - nx * h) < 1e-9;
    if (i < first_fluid) {
      EXPECT_EQ(mesh.nodes.free_surface[i], 0) << "rigid node " << i;
    } else {
      EXPECT_EQ(mesh.nodes.free_surface[i], top || free_side ? 1 : 0) << "fluid node at " << x[0] << ", " << x[1];
    }
  }
  // Faces along the wall and the floor are boundary faces, but not free surface.
  for (std::size_t f = 0; f < mesh.boundary.size(); ++f) {
    const auto& face = mesh.boundary.nodes[f];
    const bool rigid = std::size_t(face[0]) < first_fluid && std::size_t(face[1]) < first_fluid;
    EXPECT_EQ(mesh.boundary.free_surface[f], rigid ? 0 : 1);
  }
  // Area: the column [0, nx h] x [0, ny h], plus the wedge PFEM adds where the free side meets
  // the floor (the triangle floor-floor-fluid of area h^2/2), minus possibly the corner
  // triangle at the wall foot when Delaunay picks the diagonal that makes it all-rigid.
  const double column = nx * h * ny * h;
  const double area = solver::total_measure(mesh);
  EXPECT_GE(area, column - 1e-12);
  EXPECT_LE(area, column + 0.5 * h * h + 1e-12);
}

TEST(Remesh, MixedElementsTakeTheMajorityMaterial) {
  auto mesh = empty_mesh<2>();
  add_node<2>(mesh, {0, 0}, NodeKind::fluid, 1.0);
  add_node<2>(mesh, {1, 0}, NodeKind::fluid, 1.0);
  add_node<2>(mesh, {0, 1}, NodeKind::fluid, 1.0);
  mesh.nodes.material = {1, 1, 0};
  solver::remesh(mesh, filter_only());
  ASSERT_EQ(mesh.elements.size(), 1u);
  EXPECT_EQ(mesh.elements.material[0], 1);
  mesh.nodes.material = {1, 0, 0};
  mesh.nodes.kind[2] = NodeKind::rigid_noslip;  // a tie 1-1 between fluid nodes: lowest index
  mesh.nodes.material[2] = -1;
  mesh.elements = {};  // without a previous mesh (with one, its material is handed on)
  solver::remesh(mesh, filter_only());
  EXPECT_EQ(mesh.elements.material[0], 0);
}

// With a previous mesh, an element keeps the material it had, whatever its nodes vote: the
// nodes on an interface belong to one material only, and a vote would move a layer of
// elements to that material at every remesh.
TEST(Remesh, ElementsKeepTheirMaterialThroughARemesh) {
  auto mesh = empty_mesh<2>();
  add_lattice<2>(mesh, {0, 0}, {4, 4}, 0.1, 0.1);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) mesh.nodes.material[i] = mesh.nodes.x[i][1] < 0.25 ? 1 : 0;
  solver::remesh(mesh, filter_only());
  // The elements of the first row above y = 0.2 have two nodes at y = 0.2 (material 1)
  // and vote 1; give the whole upper half material 0, as prep's part elements would.
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    double y = 0.0;
    for (const auto i : mesh.elements.nodes[e]) y += mesh.nodes.x[i][1] / 3;
    mesh.elements.material[e] = y < 0.2 ? 1 : 0;
  }
  const auto before = solver::measure_per_material(mesh);
  EXPECT_NEAR(before[0], 0.4 * 0.2, 1e-12);
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_EQ(stats.materials_transferred, mesh.elements.size());
  const auto after = solver::measure_per_material(mesh);
  EXPECT_NEAR(after[0], before[0], 1e-12);
  EXPECT_NEAR(after[1], before[1], 1e-12);
}

ParticleMesh<3> perturbed_cube(unsigned seed, int n) {
  auto mesh = empty_mesh<3>();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const double h = 1.0 / n;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const bool wall = i == 0 || j == 0 || k == 0 || i == n || j == n;
        Vec<3> x{i * h, j * h, k * h};
        if (!wall)
          for (auto& c : x) c += jitter(random) * h;
        add_node<3>(mesh, x, wall ? NodeKind::rigid_noslip : NodeKind::fluid, h, {x[2], 0, -x[0]}, x[2]);
      }
  return mesh;
}

TEST(Remesh, TwoRunsGiveIdenticalMeshes) {
  auto a = perturbed_cube(7, 12), b = perturbed_cube(7, 12);
  solver::remesh(a, solver::RemeshSettings{});
  solver::remesh(b, solver::RemeshSettings{});
  EXPECT_EQ(a.elements.nodes, b.elements.nodes);
  EXPECT_EQ(a.elements.material, b.elements.material);
  EXPECT_EQ(a.boundary.nodes, b.boundary.nodes);
  EXPECT_EQ(a.nodes.x, b.nodes.x);
  EXPECT_EQ(a.nodes.free_surface, b.nodes.free_surface);
  EXPECT_GT(a.elements.size(), 1000u);
}

TEST(Remesh, InteriorNodesTooCloseAreRemovedWithoutChangingTheVolume) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1;
  add_lattice<2>(mesh, {0, 0}, {10, 10}, h, h);
  const std::size_t lattice = mesh.nodes.size();
  add_node<2>(mesh, {0.5 + 0.02, 0.5 + 0.01}, NodeKind::fluid, h);  // interior, 0.22 h from a node
  add_node<2>(mesh, {0.5 + 0.02, 1.0}, NodeKind::fluid, h);         // on the surface, 0.2 h from (0.5, 1)
  // Node management works on the mesh of the previous step: the first remesh builds it.
  EXPECT_EQ(solver::remesh(mesh, solver::RemeshSettings{}).nodes_removed, 0u);
  const auto stats = solver::remesh(mesh, solver::RemeshSettings{});
  // The interior pair loses its higher index (the added node); the pair on the surface keeps
  // both, since removing either would move the boundary.
  EXPECT_EQ(stats.nodes_removed, 1u);
  EXPECT_EQ(stats.nodes_inserted, 0u);
  EXPECT_EQ(mesh.nodes.size(), lattice + 1);
  EXPECT_EQ(mesh.nodes.a.size(), lattice + 1) << "every node array is compacted";
  EXPECT_EQ(mesh.nodes.p_rate.size(), lattice + 1);
  EXPECT_EQ(mesh.nodes.h.size(), lattice + 1);
  EXPECT_EQ(mesh.nodes.x[lattice], (Vec<2>{0.52, 1.0})) << "the surviving added node is the one on the surface";
  EXPECT_EQ(mesh.nodes.free_surface[lattice], 1);
  EXPECT_NEAR(solver::total_measure(mesh), 1.0, 1e-12);
}

TEST(Remesh, NodesAreInsertedInLargeElementsWithInterpolatedValues) {
  auto mesh = empty_mesh<2>();
  const double h = 0.1, spacing = 1.6 * h;  // the nodes spread to 1.6 h: elements too large
  add_lattice<2>(mesh, {0, 0}, {5, 5}, spacing, h);
  // A linear field, which P1 interpolation must reproduce exactly at the inserted nodes.
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const auto& x = mesh.nodes.x[i];
    mesh.nodes.v[i] = {x[0], 2 * x[1]};
    mesh.nodes.p[i] = 3 * x[0] - x[1];
    mesh.nodes.a[i] = {-x[1], 0.5};
    mesh.nodes.p_rate[i] = x[0] * 7;
  }
  const std::size_t before = mesh.nodes.size();
  EXPECT_EQ(solver::remesh(mesh, solver::RemeshSettings{}).nodes_inserted, 0u) << "the first remesh builds the mesh";
  const auto stats = solver::remesh(mesh, solver::RemeshSettings{});
  // One node per square, at the midpoint of its diagonal: the longest edge of both its
  // triangles, split once.
  EXPECT_EQ(stats.nodes_inserted, 5u * 5u);
  ASSERT_EQ(mesh.nodes.size(), before + stats.nodes_inserted);
  for (std::size_t i = before; i < mesh.nodes.size(); ++i) {
    const auto& x = mesh.nodes.x[i];
    EXPECT_NEAR(mesh.nodes.v[i][0], x[0], 1e-14);
    EXPECT_NEAR(mesh.nodes.v[i][1], 2 * x[1], 1e-14);
    EXPECT_NEAR(mesh.nodes.p[i], 3 * x[0] - x[1], 1e-14);
    EXPECT_NEAR(mesh.nodes.a[i][0], -x[1], 1e-14);
    EXPECT_NEAR(mesh.nodes.p_rate[i], 7 * x[0], 1e-13);
    EXPECT_EQ(mesh.nodes.kind[i], NodeKind::fluid);
    EXPECT_EQ(mesh.nodes.material[i], 0);
    EXPECT_NEAR(mesh.nodes.h[i], h, 1e-15);
  }
  EXPECT_NEAR(solver::total_measure(mesh), std::pow(5 * spacing, 2), 1e-12) << "insertion keeps the domain";
  EXPECT_EQ(stats.isolated_nodes, 0u);
}

TEST(Remesh, InsertionIn3DKeepsTheVolumeAndGivesAValidMesh) {
  auto mesh = empty_mesh<3>();
  const double h = 0.1, spacing = 1.45 * h;  // elements too large, circumradius still < alpha h
  add_lattice<3>(mesh, {0, 0, 0}, {4, 4, 4}, spacing, h);
  solver::remesh(mesh, solver::RemeshSettings{});
  const double volume = std::pow(4 * spacing, 3);
  EXPECT_NEAR(solver::total_measure(mesh), volume, 1e-12);
  const auto stats = solver::remesh(mesh, solver::RemeshSettings{});
  EXPECT_GE(stats.nodes_inserted, 4u * 4u * 4u) << "at least one split in each of the 64 cubes";
  EXPECT_NEAR(solver::total_measure(mesh), volume, 1e-12) << "midpoint insertion keeps the domain";
  for (const auto& element : mesh.elements.nodes)
    for (const auto i : element) ASSERT_LT(static_cast<std::size_t>(i), mesh.nodes.size());
}

// The Taylor-Green cell flow v = (sin pi x cos pi y, -cos pi x sin pi y) in the unit box is
// divergence-free and tangent to the box's sides: advected exactly, the nodes keep filling
// the unit square, so the meshed area must stay 1. The flow stretches the node cloud (by
// e^pi near the stagnation corners over t = 1): without node management the alpha test
// tears the stretched mesh (measured: 21.5% of the area lost, 48 isolated nodes); with it,
// the remesher keeps the domain within 1%.
double taylor_green_area_after(double end_time, bool manage, std::size_t& isolated) {
  const auto velocity = [](const Vec<2>& x) {
    return Vec<2>{std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]), -std::cos(M_PI * x[0]) * std::sin(M_PI * x[1])};
  };
  auto mesh = empty_mesh<2>();
  add_lattice<2>(mesh, {0, 0}, {20, 20}, 0.05, 0.05);
  solver::RemeshSettings settings;
  settings.manage_nodes = manage;
  settings.conserve_volume = false;  // node management alone (the correction would hide it)
  solver::remesh(mesh, settings);
  const double dt = 0.01;
  for (int step = 0; step < static_cast<int>(std::lround(end_time / dt)); ++step) {
    for (auto& x : mesh.nodes.x) {  // RK4: the advection error stays far below the test's 1%
      const auto k1 = velocity(x);
      const auto k2 = velocity(solver::add(x, solver::scale(k1, dt / 2)));
      const auto k3 = velocity(solver::add(x, solver::scale(k2, dt / 2)));
      const auto k4 = velocity(solver::add(x, solver::scale(k3, dt)));
      x = solver::add(x, solver::scale(solver::add(solver::add(k1, solver::scale(k2, 2)), solver::add(solver::scale(k3, 2), k4)), dt / 6));
    }
    isolated = solver::remesh(mesh, settings).isolated_nodes;
  }
  return solver::total_measure(mesh);
}

TEST(Remesh, NodeManagementKeepsTheDomainOfAStretchingFlow) {
  std::size_t isolated = 0;
  EXPECT_NEAR(taylor_green_area_after(1.0, true, isolated), 1.0, 0.01);
  EXPECT_EQ(isolated, 0u);
  EXPECT_LT(taylor_green_area_after(1.0, false, isolated), 0.9) << "the test flow must be one that needs node management";
}

TEST(Remesh, CoincidentFluidNodesAreMerged) {
  auto mesh = empty_mesh<2>();
  add_lattice<2>(mesh, {0, 0}, {4, 4}, 0.1, 0.1);
  add_node<2>(mesh, {0.2, 0.2}, NodeKind::fluid, 0.1);  // exactly on a lattice node
  const auto stats = solver::remesh(mesh, filter_only());
  EXPECT_EQ(stats.nodes_removed, 1u);
  EXPECT_EQ(mesh.nodes.size(), 25u);
  EXPECT_EQ(stats.isolated_nodes, 0u);
  for (const auto& element : mesh.elements.nodes)
    for (const auto i : element) ASSERT_LT(static_cast<std::size_t>(i), mesh.nodes.size());
}

}  // namespace
}  // namespace slidewave

namespace slidewave {
namespace {

using solver::NodeKind;
using solver::ParticleMesh;
using solver::Vec;

// A water column of n^Dim cells of size h standing on a rigid floor, against rigid walls at
// x = 0 (and y = 0 in 3D), spread by the flow v = s (x / (Dim - 1), [y / 2,] -z): divergence-free
// and tangent to the floor and the walls, so the water keeps its volume EXACTLY while its front
// runs along the floor over new floor nodes, where the remesher wets the floor, as in the dam
// break. The nodes are advected by the exact solution (x e^(st / (Dim - 1)), z e^(-st)). With
// two materials the half x < width / 2 against the wall is material 1, the interface plane of
// nodes included (prep gives an interface node to the first part listed), the elements by the
// part they lie in; both materials then have a free surface (the top) for the correction.
// (With the interface horizontal, the lower material's only free surface is its front on the
// floor, too small to take the wetting volume there: measured 6% in 2D, 12% in 3D.)
struct Spreading {
  double max_change = 0.0;              // max over the remeshes of |V - V0| / V0
  std::vector<double> max_change_material;
  // max over the run of |V_m / V0_m - V / V0|: how far a material's volume strays from its
  // share of the whole, the steps included (the walls that do not follow the flow change the
  // whole a little; the remesher shares a step's change between materials in contact)
  std::vector<double> max_share_error;
  std::size_t inserted = 0, remeshes = 0;
};

template <int Dim>
Spreading spread_column(bool conserve, bool two_materials, bool vote_only = false) {
  const int n = 8;
  const double h = 0.05, height = n * h;
  ParticleMesh<Dim> mesh;
  mesh.material_names = {"water", "slide"};
  // Lattice points i h, i in [0, 4n] horizontally and [0, n + 2] vertically.
  std::array<int, Dim> i{};
  while (true) {
    Vec<Dim> x{};
    for (int d = 0; d < Dim; ++d) x[d] = i[d] * h;
    const int k = i[Dim - 1];
    bool on_wall = false, beyond = false, inside = k >= 1 && k <= n;
    Vec<Dim> normal{};
    for (int d = 0; d < Dim - 1; ++d) {
      if (i[d] == 0) on_wall = true, normal[d] = -1;
      if (i[d] > n) inside = false;
      if (i[d] > n + 2) beyond = true;
    }
    if (k == 0) {
      normal = {};
      normal[Dim - 1] = -1;
      solver::testing::add_node<Dim>(mesh, x, NodeKind::rigid_noslip, normal, h, -1);  // the floor, up to 4n
    } else if (on_wall && !beyond) {
      solver::testing::add_node<Dim>(mesh, x, NodeKind::rigid_noslip, normal, h, -1);  // the walls, up to n + 2
    } else if (inside) {
      solver::testing::add_node<Dim>(mesh, x, NodeKind::fluid, {}, h, two_materials && i[0] <= n / 2 ? 1 : 0);
    }
    int d = 0;
    while (d < Dim && ++i[d] > (d == Dim - 1 ? n + 2 : 4 * n)) i[d++] = 0;
    if (d == Dim) break;
  }
  solver::RemeshSettings settings;
  settings.conserve_volume = conserve;
  solver::remesh(mesh, settings);
  if (two_materials)  // the elements by part, as prep gives them
    for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
      double x = 0.0;
      for (const auto node : mesh.elements.nodes[e]) x += mesh.nodes.x[node][0] / (Dim + 1);
      mesh.elements.material[e] = x < height / 2 ? 1 : 0;
    }
  // The column wall to wall, plus the wedges Delaunay puts between its front and the floor.
  const double volume0 = solver::total_measure(mesh);
  EXPECT_NEAR(volume0, std::pow(height, Dim), 0.06 * std::pow(height, Dim));
  const auto material0 = solver::measure_per_material(mesh);
  Spreading result;
  result.max_change_material.assign(2, 0.0);
  result.max_share_error.assign(2, 0.0);
  const double s = 1.0, dt = 0.02;
  double change = 0.0;
  std::vector<double> material_change(2, 0.0);
  for (int step = 1; step * dt <= std::log(2.0) / s * (Dim - 1) + 1e-9; ++step) {
    for (std::size_t k = 0; k < mesh.nodes.size(); ++k) {
      if (mesh.nodes.kind[k] != NodeKind::fluid) continue;
      // Exact flow from the node's position one step ago (inserted nodes start mid-way).
      auto& x = mesh.nodes.x[k];
      for (int d = 0; d < Dim - 1; ++d) x[d] *= std::exp(s * dt / (Dim - 1));
      x[Dim - 1] *= std::exp(-s * dt);
    }
    const double before = solver::total_measure(mesh);
    const auto material_before = solver::measure_per_material(mesh);
    if (vote_only) mesh.elements = {};  // no previous mesh: the majority of the nodes decides
    const auto stats = solver::remesh(mesh, settings);
    mesh.nodes.x_old = mesh.nodes.x;  // the step start, as the time loop records it (interface balance)
    if (std::getenv("SLIDEWAVE_VERBOSE"))
      std::printf("step %d: before %.6g rebuilt %.6g after %.6g moved %zu offset %.3g inserted %zu removed %zu\n", step,
                  before / volume0, stats.volume_rebuilt / volume0, stats.volume_after / volume0, stats.surface_nodes_moved,
                  stats.max_surface_offset, stats.nodes_inserted, stats.nodes_removed);
    result.inserted += stats.nodes_inserted;
    ++result.remeshes;
    // The remeshes' own changes, summed: the rigid nodes do not follow the flow, which
    // changes the volume a little between two remeshes (the test's, not the remesher's).
    change += (solver::total_measure(mesh) - before) / volume0;
    result.max_change = std::max(result.max_change, std::abs(change));
    const auto material = solver::measure_per_material(mesh);
    if (std::getenv("SLIDEWAVE_VERBOSE") && two_materials)
      std::printf("  materials %+.3e %+.3e transferred %zu of %zu\n", (material[0] - material_before[0]) / material0[0],
                  (material[1] - material_before[1]) / material0[1], stats.materials_transferred, mesh.elements.size());
    for (std::size_t m = 0; m < 2 && two_materials; ++m) {
      material_change[m] += (material[m] - material_before[m]) / material0[m];
      result.max_change_material[m] = std::max(result.max_change_material[m], std::abs(material_change[m]));
      const double share = material[m] / material0[m] - solver::total_measure(mesh) / volume0;
      result.max_share_error[m] = std::max(result.max_share_error[m], std::abs(share));
    }
  }
  return result;
}

// The dam break gained 8% of water by T = 2.6, all of it in the remeshes (bench/remesh
// remesh_volume_audit: +9.9% from the remeshes, -1.7% from the scheme): wetting the floor ahead
// of the front and filling the gaps the node insertion narrows at the free surface. The
// volume correction restores each remesh's volume on the free surface.
TEST(RemeshVolume, ASpreadingColumnKeepsItsArea) {
  const auto conserved = spread_column<2>(true, false);
  const auto raw = spread_column<2>(false, false);
  std::printf("2D spreading column: max |dV| %.2e with the correction, %.2e without (%zu nodes inserted)\n",
              conserved.max_change, raw.max_change, raw.inserted);
  EXPECT_GT(raw.inserted, 0u) << "the flow stretches the mesh: nodes are inserted";
  EXPECT_GT(raw.max_change, 0.01) << "without the correction the remesher changes the area (the test can fail)";
  EXPECT_LT(conserved.max_change, 1e-6);
}

TEST(RemeshVolume, ASpreadingBlockKeepsItsVolumeIn3D) {
  const auto conserved = spread_column<3>(true, false);
  const auto raw = spread_column<3>(false, false);
  std::printf("3D spreading column: max |dV| %.2e with the correction, %.2e without (%zu nodes inserted)\n",
              conserved.max_change, raw.max_change, raw.inserted);
  EXPECT_GT(raw.max_change, 0.01) << "without the correction the remesher changes the volume (the test can fail)";
  // Not to round-off as in 2D (measured 1.3e-5; 3.1e-3 when the correction pinned the
  // nodes of a flipped sliver instead of bounding their offsets): the Delaunay tetrahedra of
  // the lattice include flat slivers at the surface, which hold their nodes nearly still.
  // 1.44e-3 since node insertion no longer splits edges from the surface to dry wall nodes
  // (remesh.cpp, splittable): two remeshes (9 and 17 of the run) leave +7e-4 and +8e-4 that
  // the bounded offsets do not take back in one pass.
  EXPECT_LT(conserved.max_change, 2e-3);
}

// Issue 4: each material within 2% over a whole run. The majority vote alone moves the
// layer of elements above the interface row (nodes of the lower material) to the lower
// material at the first remesh, and more as the mesh is rebuilt. Measured with the balance of
// the interfaces: share errors below 1e-4 (2D and 3D), the whole drifting by 0.7% (2D) and
// 2.8% (3D) through the walls that do not follow the test's flow.
TEST(RemeshVolume, TwoMaterialsKeepTheirVolumes) {
  for (const bool three_d : {false, true}) {
    const auto kept = three_d ? spread_column<3>(true, true) : spread_column<2>(true, true);
    const auto vote = three_d ? spread_column<3>(true, true, true) : spread_column<2>(true, true, true);
    std::printf("%dD two materials: share error water %.2e slide %.2e (remeshes' own changes %.2e %.2e); by the vote alone %.2e %.2e\n",
                three_d ? 3 : 2, kept.max_share_error[0], kept.max_share_error[1], kept.max_change_material[0],
                kept.max_change_material[1], vote.max_share_error[0], vote.max_share_error[1]);
    EXPECT_GT(std::max(vote.max_share_error[0], vote.max_share_error[1]), 0.05) << "the vote moves material";
    EXPECT_LT(kept.max_share_error[0], 0.005);
    EXPECT_LT(kept.max_share_error[1], 0.005);
  }
}

}  // namespace
}  // namespace slidewave
