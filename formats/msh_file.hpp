// Reader of gmsh MSH 4.1 ASCII files: what `slidewave prep` writes through the gmsh API
// (DESIGN.md, Files between stages), read here without linking gmsh so that the run stage
// depends only on this parser.
//
// What a mesh.msh holds for slidewave: nodes, linear elements (2-node lines, 3-node triangles,
// 4-node tetrahedra) grouped by geometric entity, and physical groups that name those entities
// (`water`, `landslide`, `terrain`, `basal`, `dam`, `wall`, `slip`). An element belongs to every
// physical group of its entity. Point elements are skipped; any other element type (quads,
// second order) is refused since the solver is P1-P1 on simplices.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace slidewave::formats {

// All elements of one simplex type, with the entity each comes from.
struct MshElements {
  int nodes_per_element = 0;            // 2 lines, 3 triangles, 4 tetrahedra
  std::vector<std::int32_t> nodes;      // flat, nodes_per_element per element, 0-based node index
  std::vector<std::int32_t> entity_tag; // gmsh entity of each element (dimension = element's)
  std::size_t size() const { return entity_tag.size(); }
  std::int32_t node(std::size_t element, int local) const {
    return nodes[element * static_cast<std::size_t>(nodes_per_element) + static_cast<std::size_t>(local)];
  }
};

struct MshPhysicalGroup {
  int dim = 0;
  int tag = 0;
  std::string name;  // from $PhysicalNames; the tag as text when the group has no name
};

struct MshFile {
  std::filesystem::path path;
  std::vector<std::array<double, 3>> nodes;  // coordinates, 0-based index
  std::vector<std::int64_t> node_tags;       // gmsh tag of each node
  MshElements lines{2, {}, {}};
  MshElements triangles{3, {}, {}};
  MshElements tetrahedra{4, {}, {}};
  std::vector<MshPhysicalGroup> physical_groups;
  // (dim, entity tag) -> physical tags of that entity, from $Entities.
  std::map<std::pair<int, int>, std::vector<int>> entity_physical_tags;

  // Highest dimension that has elements (3 if tetrahedra, 2 if triangles, ...; 0 if none).
  int dimension() const;
  // Elements of dimension dim (1 lines, 2 triangles, 3 tetrahedra).
  const MshElements& elements_of_dim(int dim) const;
  // Names of the physical groups the entity (dim, tag) belongs to.
  std::vector<std::string> group_names(int dim, int entity_tag) const;
  // Indices into elements_of_dim(dim) of the elements in the physical group `name`.
  std::vector<std::size_t> elements_in_group(int dim, const std::string& name) const;
  // Whether a physical group of that dimension and name exists.
  bool has_group(int dim, const std::string& name) const;
};

// Reads an MSH 4.1 ASCII file. Throws formats::InputError naming the file and the line for a
// missing file, another version, a binary file, a truncated or malformed section, an
// unsupported element type, or an element that refers to a node that is not in $Nodes.
MshFile read_msh(const std::filesystem::path& path);

}  // namespace slidewave::formats
