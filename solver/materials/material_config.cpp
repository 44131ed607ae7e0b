#include "solver/materials/material_config.hpp"

#include <numbers>

namespace slidewave::solver {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

MaterialModel model_of(formats::MaterialModel model) {
  switch (model) {
    case formats::MaterialModel::newtonian:
      return MaterialModel::newtonian;
    case formats::MaterialModel::bingham:
      return MaterialModel::bingham;
    case formats::MaterialModel::frictional_viscoplastic:
      return MaterialModel::frictional_viscoplastic;
  }
  return MaterialModel::newtonian;
}

}  // namespace

Material material_from_section(const formats::MaterialSection& section) {
  Material material;
  material.name = section.name;
  material.model = model_of(section.model);
  material.density = section.density;
  material.viscosity = section.viscosity;
  material.bulk_modulus = section.bulk_modulus;
  material.yield_stress = section.yield_stress;
  material.cohesion = section.cohesion;
  material.friction_angle = radians(section.friction_angle);
  material.basal_friction_angle = section.basal_friction_angle ? radians(*section.basal_friction_angle) : -1.0;
  material.basal_cohesion = section.basal_cohesion ? *section.basal_cohesion : -1.0;
  material.basal_plane = section.basal_layer == "plane";
  material.regularization = section.regularization;
  return material;
}

MaterialTable material_table_from_case(const formats::CaseConfig& config) {
  MaterialTable table;
  for (const auto& [name, section] : config.materials) {
    Material material = material_from_section(section);
    if (material.name.empty()) material.name = name;
    table.materials.push_back(std::move(material));
  }
  // The pore fluid by index (the case file checked that it names another, Newtonian material).
  std::size_t i = 0;
  for (const auto& [name, section] : config.materials) {
    if (section.pore_fluid) table.materials[i].pore_fluid = material_index(table, *section.pore_fluid);
    ++i;
  }
  return table;
}

int material_index(const MaterialTable& table, const std::string& name) {
  for (std::size_t i = 0; i < table.materials.size(); ++i)
    if (table.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace slidewave::solver
