// Lab cases (dam breaks, flumes): a gmsh .geo file that already names its physical groups as
// DESIGN.md does (2D: surfaces, 3D: volumes `water`, `landslide`; boundaries `wall`, `slip`,
// `terrain`, `basal`, `dam`) is meshed as it stands and written as mesh.msh.
#pragma once

#include <filesystem>

#include "formats/atomic_file.hpp"

#include "preproc/mesh_statistics.hpp"

namespace slidewave::preproc {

// Opens `geo`, meshes it in `dimension` (2 or 3), checks that it has at least one named
// physical group of that dimension with elements, and writes MSH 4.1 ASCII to `msh`
// atomically. Throws formats::InputError (naming the .geo) for unreadable files or missing groups.
// size > 0 (case key mesh.size): every element about that size, instead of the sizes the
// .geo gives its points, so one .geo serves every resolution of a lab case.
MeshStatistics mesh_geo_file(const std::filesystem::path& geo, int dimension, const std::filesystem::path& msh,
                             formats::Overwrite overwrite = formats::Overwrite::allow, double size = 0.0);

}  // namespace slidewave::preproc
