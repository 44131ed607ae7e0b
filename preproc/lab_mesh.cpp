#include "preproc/lab_mesh.hpp"

#include <fmt/format.h>

#include <exception>

#include "formats/errors.hpp"
#include "preproc/gmsh_session.hpp"

namespace slidewave::preproc {
namespace {

using formats::Diagnostic;
using formats::InputError;

const char* part_kind(int dimension) { return dimension == 3 ? "volume" : "surface"; }

// The parts the solver moves are the physical groups of the mesh's own dimension.
void require_named_part_groups(const std::filesystem::path& geo, int dimension) {
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, dimension);
  if (groups.empty())
    throw InputError(Diagnostic{geo, 0, "geometry.geo",
                                fmt::format("defines no physical {0} group: add e.g. Physical {1}(\"water\") = {{...}}; "
                                            "the solver moves only the {0}s of named groups (water, landslide)",
                                            part_kind(dimension), dimension == 3 ? "Volume" : "Surface")});
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty())
      throw InputError(Diagnostic{geo, 0, "geometry.geo",
                                  fmt::format("physical {} group {} has no name: name it (water, landslide, ...) so "
                                              "[parts] can give it a material",
                                              part_kind(dimension), tag)});
  }
}

}  // namespace

MeshStatistics mesh_geo_file(const std::filesystem::path& geo, int dimension, const std::filesystem::path& msh,
                             formats::Overwrite overwrite, double size) {
  if (dimension != 2 && dimension != 3)
    throw InputError(Diagnostic{geo, 0, "geometry.dimension", fmt::format("must be 2 or 3 (got {})", dimension)});
  if (!std::filesystem::is_regular_file(geo))
    throw InputError(Diagnostic{geo, 0, "geometry.geo", "file not found"});

  GmshSession session;
  try {
    gmsh::open(geo.string());
  } catch (...) {  // gmsh 4.8 throws non-std types on parse errors
    std::string details;
    for (const auto& e : session.errors()) details += "\n  " + e;
    throw InputError(Diagnostic{geo, 0, "geometry.geo", "gmsh cannot read this file" + details});
  }
  if (!session.errors().empty()) {
    std::string details;
    for (const auto& e : session.errors()) details += "\n  " + e;
    throw InputError(Diagnostic{geo, 0, "geometry.geo", "gmsh reported errors while reading it" + details});
  }
  require_named_part_groups(geo, dimension);

  if (size > 0.0) {
    gmsh::option::setNumber("Mesh.MeshSizeMin", size);
    gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  }
  gmsh::model::mesh::generate(dimension);
  // Linear simplices only: the solver is P1-P1.
  gmsh::model::mesh::setOrder(1);
  MeshStatistics stats = collect_mesh_statistics();
  for (const auto& g : stats.groups)
    if (g.dimension == dimension && g.elements == 0)
      throw InputError(Diagnostic{geo, 0, "geometry.geo",
                                  fmt::format("physical {} group \"{}\" has no elements after meshing",
                                              part_kind(dimension), g.name)});
  session.write_msh_atomically(msh, overwrite);
  return stats;
}

}  // namespace slidewave::preproc
