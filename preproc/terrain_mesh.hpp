// Rasters -> tetrahedral meshes of the landslide and the lake, triangulated rigid terrain and
// dam, all sharing nodes where they touch, written as mesh.msh (physical groups of DESIGN.md).
//
// The route (robust on rough DEMs, exact volumes for the piecewise-linear surfaces):
//  1. a graded triangulation of the AOI in plan (gmsh 2D, the dam footprint embedded, sizes
//     from [mesh] growing away from the slide and the lake);
//  2. every plan triangle is cut along the shoreline (DEM = level) and the slide's rim
//     (DEM = failure surface), where the linear interpolants change sign, so each piece is
//     wholly wet or dry, wholly slide or not: the mesh boundary follows the rasters' contours;
//  3. the pieces are lifted into closed triangulated shells: failure surface (basal), DEM
//     (slide top / lake bed), reservoir level (lake top), vertical walls where the lake or the
//     slide is cut by the AOI or the dam; the lake is the flood fill of wet pieces from the seed
//     with the dam as a barrier;
//  4. gmsh's 3D Delaunay mesher fills the shells with tetrahedra of the part's size.
// Volumes then differ from the rasters only by how the plan mesh samples them.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/case_config.hpp"
#include "preproc/raster_analysis.hpp"
#include "preproc/terrain_inputs.hpp"

namespace slidewave::preproc {

// Meshes and writes `msh`; returns the report's mesh part (statistics, elevation error).
nlohmann::ordered_json build_terrain_mesh(const formats::CaseConfig& config, const TerrainInputs& inputs,
                                          const RasterAnalysis& rasters, const std::filesystem::path& msh,
                                          formats::Overwrite overwrite);

}  // namespace slidewave::preproc
