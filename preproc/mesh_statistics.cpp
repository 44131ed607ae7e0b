#include "preproc/mesh_statistics.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

namespace slidewave::preproc {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 minus(const double* p, const double* q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double dot(const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }
Vec3 cross(const Vec3& u, const Vec3& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

double triangle_area(const double* a, const double* b, const double* c) {
  const Vec3 n = cross(minus(b, a), minus(c, a));
  return 0.5 * std::sqrt(dot(n, n));
}

double tetrahedron_volume(const double* a, const double* b, const double* c, const double* d) {
  return dot(minus(b, a), cross(minus(c, a), minus(d, a))) / 6.0;
}

// gmsh element types of the linear simplices prep writes.
constexpr int line2 = 1, triangle3 = 2, tetrahedron4 = 4;

}  // namespace

double simplex_quality(const double* a, const double* b, const double* c) {
  // Mean ratio: 4 sqrt(3) A / sum of squared edge lengths (1 for equilateral).
  const Vec3 e[3] = {minus(b, a), minus(c, b), minus(a, c)};
  const double sum_sq = dot(e[0], e[0]) + dot(e[1], e[1]) + dot(e[2], e[2]);
  return sum_sq > 0 ? 4.0 * std::sqrt(3.0) * triangle_area(a, b, c) / sum_sq : 0.0;
}

double simplex_quality(const double* a, const double* b, const double* c, const double* d) {
  // Mean ratio: 12 (3 |V|)^(2/3) / sum of squared edge lengths (1 for the regular tetrahedron).
  const Vec3 e[6] = {minus(b, a), minus(c, a), minus(d, a), minus(c, b), minus(d, b), minus(d, c)};
  double sum_sq = 0.0;
  for (const auto& v : e) sum_sq += dot(v, v);
  const double volume = std::abs(tetrahedron_volume(a, b, c, d));
  return sum_sq > 0 ? 12.0 * std::cbrt(3.0 * volume * 3.0 * volume) / sum_sq : 0.0;
}

const GroupStatistics* MeshStatistics::find(const std::string& name) const {
  for (const auto& g : groups)
    if (g.name == name) return &g;
  return nullptr;
}

MeshStatistics collect_mesh_statistics() {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);  // each node once
  std::unordered_map<std::size_t, std::size_t> index_of;
  index_of.reserve(node_tags.size());
  for (std::size_t i = 0; i < node_tags.size(); ++i) index_of.emplace(node_tags[i], i);
  auto xyz = [&](std::size_t tag) { return &coords[3 * index_of.at(tag)]; };

  MeshStatistics stats;
  std::set<std::size_t> used_nodes;
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  for (const auto& [dim, group_tag] : groups) {
    GroupStatistics g;
    g.dimension = dim;
    gmsh::model::getPhysicalName(dim, group_tag, g.name);
    g.min_quality = std::numeric_limits<double>::infinity();
    double quality_sum = 0.0;
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, group_tag, entities);
    for (int entity : entities) {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> element_tags, element_nodes;
      gmsh::model::mesh::getElements(types, element_tags, element_nodes, dim, entity);
      for (std::size_t t = 0; t < types.size(); ++t) {
        const auto& n = element_nodes[t];
        const int type = types[t];
        const std::size_t per = type == tetrahedron4 ? 4 : type == triangle3 ? 3 : type == line2 ? 2 : 0;
        if (per == 0) continue;  // prep writes linear simplices only
        for (std::size_t e = 0; e + per <= n.size(); e += per) {
          for (std::size_t k = 0; k < per; ++k) used_nodes.insert(n[e + k]);
          double measure = 0.0, quality = 1.0;
          if (per == 4) {
            measure = std::abs(tetrahedron_volume(xyz(n[e]), xyz(n[e + 1]), xyz(n[e + 2]), xyz(n[e + 3])));
            quality = simplex_quality(xyz(n[e]), xyz(n[e + 1]), xyz(n[e + 2]), xyz(n[e + 3]));
          } else if (per == 3) {
            measure = triangle_area(xyz(n[e]), xyz(n[e + 1]), xyz(n[e + 2]));
            quality = simplex_quality(xyz(n[e]), xyz(n[e + 1]), xyz(n[e + 2]));
          } else {
            const Vec3 d = minus(xyz(n[e + 1]), xyz(n[e]));
            measure = std::sqrt(dot(d, d));
          }
          g.measure += measure;
          ++g.elements;
          quality_sum += quality;
          g.min_quality = std::min(g.min_quality, quality);
          if (quality < 0.1) ++g.poor_elements;
        }
      }
    }
    if (g.elements == 0) g.min_quality = 0.0;
    g.mean_quality = g.elements ? quality_sum / static_cast<double>(g.elements) : 0.0;
    stats.groups.push_back(std::move(g));
  }
  std::sort(stats.groups.begin(), stats.groups.end(), [](const auto& a, const auto& b) {
    return a.dimension != b.dimension ? a.dimension > b.dimension : a.name < b.name;
  });
  stats.nodes = used_nodes.size();
  return stats;
}

}  // namespace slidewave::preproc
