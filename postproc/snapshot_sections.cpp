#include "postproc/snapshot_sections.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "solver/monitors/hdf5_io.hpp"
#include "solver/monitors/sections.hpp"

namespace slidewave::postproc {

namespace fs = std::filesystem;
namespace mon = solver::monitors;

namespace {

struct SnapshotFields {
  double time = 0.0;
  int dimension = 0;
  std::vector<std::string> material_names;
  const mon::h5::Dataset* coordinates = nullptr;
  const mon::h5::Dataset* connectivity = nullptr;
  const mon::h5::Dataset* velocity = nullptr;
  const mon::h5::Dataset* element_material = nullptr;
};

SnapshotFields fields_of(const mon::h5::File& file, const fs::path& path) {
  SnapshotFields f;
  f.time = file.attribute("time");
  f.dimension = static_cast<int>(file.attribute("dimension"));
  for (const auto& [name, text] : file.text_attributes)
    if (name == "material_names") {
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) f.material_names.push_back(line);
    }
  f.coordinates = file.find("coordinates");
  f.connectivity = file.find("connectivity");
  f.velocity = file.find("velocity");
  f.element_material = file.find("element_material");
  if (!f.coordinates || !f.connectivity || !f.velocity || !f.element_material)
    throw std::runtime_error(path.string() + ": not a slidewave snapshot (coordinates, connectivity, velocity, "
                                             "element_material expected)");
  return f;
}

template <int Dim>
solver::ParticleMesh<Dim> mesh_of(const SnapshotFields& f) {
  solver::ParticleMesh<Dim> mesh;
  const std::size_t n = f.coordinates->shape.at(0), e = f.connectivity->shape.at(0);
  mesh.nodes.x.resize(n);
  mesh.nodes.v.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < Dim; ++k) {
      mesh.nodes.x[i][k] = f.coordinates->values[i * Dim + k];
      mesh.nodes.v[i][k] = f.velocity->values[i * Dim + k];
    }
  mesh.elements.nodes.resize(e);
  mesh.elements.material.resize(e);
  for (std::size_t k = 0; k < e; ++k) {
    for (int a = 0; a <= Dim; ++a)
      mesh.elements.nodes[k][a] = static_cast<std::int32_t>(f.connectivity->values[k * (Dim + 1) + a]);
    mesh.elements.material[k] = static_cast<std::int32_t>(f.element_material->values[k]);
  }
  mesh.material_names = f.material_names;
  return mesh;
}

}  // namespace

std::vector<fs::path> list_snapshots(const fs::path& run_dir) {
  std::vector<fs::path> files;
  const fs::path dir = run_dir / "snapshots";
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("step_", 0) == 0 && entry.path().extension() == ".h5") files.push_back(entry.path());
  }
  // step_NNNNNN with six digits or more: order by length, then by name.
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const std::string sa = a.filename().string(), sb = b.filename().string();
    return sa.size() != sb.size() ? sa.size() < sb.size() : sa < sb;
  });
  return files;
}

Series sections_from_snapshots(const std::vector<fs::path>& snapshots, const std::vector<mon::SectionSpec>& sections,
                               const std::function<mon::MaterialRole(const std::string&)>& role_of_name) {
  Series series;
  for (const auto& s : sections) {
    Station station{"section", s.name, {}};
    for (const char* q : {"water_discharge", "water_area", "water_max_level", "water_mean_level", "slide_discharge",
                          "slide_area"})
      station.quantities.push_back({q, "", "", {}});
    series.stations.push_back(std::move(station));
  }
  for (const auto& path : snapshots) {
    const mon::h5::File file = mon::h5::read(path);
    const SnapshotFields f = fields_of(file, path);
    std::vector<mon::MaterialRole> roles;
    for (const auto& name : f.material_names) roles.push_back(role_of_name(name));
    std::vector<mon::SectionValues> values;
    if (f.dimension == 3) values = mon::SectionSampler<3>(sections, roles).sample(mesh_of<3>(f));
    else if (f.dimension == 2) values = mon::SectionSampler<2>(sections, roles).sample(mesh_of<2>(f));
    else throw std::runtime_error(path.string() + ": dimension must be 2 or 3");
    const bool three = f.dimension == 3;
    series.time.push_back(f.time);
    for (std::size_t k = 0; k < sections.size(); ++k) {
      auto& q = series.stations[k].quantities;
      const double v[] = {values[k].water_discharge, values[k].water_area, values[k].water_max_level,
                          values[k].water_mean_level, values[k].slide_discharge, values[k].slide_area};
      const char* units[] = {three ? "m3 s-1" : "m2 s-1", three ? "m2" : "m", "m", "m", three ? "m3 s-1" : "m2 s-1",
                             three ? "m2" : "m"};
      for (std::size_t c = 0; c < q.size(); ++c) {
        q[c].values.push_back(v[c]);
        q[c].units = units[c];
      }
    }
  }
  return series;
}

}  // namespace slidewave::postproc
