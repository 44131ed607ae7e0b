// The [materials.NAME] sections of the case file as the solver's material table.
//
// The case file gives angles in degrees (DESIGN: units); the laws take radians. The table
// lists the materials in the case's order of names (formats keeps them in a sorted map),
// so the index of a material, and with it the tie rule of mixed elements, does not depend
// on the order of the sections in case.toml.
#pragma once

#include "formats/case_config.hpp"
#include "solver/materials/material.hpp"

#include <string>

namespace slidewave::solver {

Material material_from_section(const formats::MaterialSection& section);

// All materials of the case. Index = position in CaseConfig::materials (sorted names).
MaterialTable material_table_from_case(const formats::CaseConfig& config);

// Index of a material name in a table; -1 if absent.
int material_index(const MaterialTable& table, const std::string& name);

}  // namespace slidewave::solver
