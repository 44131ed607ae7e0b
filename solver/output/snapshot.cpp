#include "solver/output/snapshot.hpp"

#include <cstdio>
#include <sstream>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"
#include "solver/output/hdf5_file.hpp"

namespace slidewave::solver::output {

namespace {

constexpr const char* format_name = "slidewave snapshot";
constexpr std::int64_t format_version = 1;

template <std::size_t N>
std::vector<double> flatten(const std::vector<std::array<double, N>>& values) {
  std::vector<double> flat;
  flat.reserve(values.size() * N);
  for (const auto& v : values) flat.insert(flat.end(), v.begin(), v.end());
  return flat;
}

template <std::size_t N>
std::vector<std::int32_t> flatten(const std::vector<std::array<std::int32_t, N>>& values) {
  std::vector<std::int32_t> flat;
  flat.reserve(values.size() * N);
  for (const auto& v : values) flat.insert(flat.end(), v.begin(), v.end());
  return flat;
}

template <typename Enum>
std::vector<std::uint8_t> as_bytes(const std::vector<Enum>& values) {
  std::vector<std::uint8_t> bytes(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) bytes[i] = static_cast<std::uint8_t>(values[i]);
  return bytes;
}

template <typename T, std::size_t N>
std::vector<std::array<T, N>> unflatten(const std::vector<T>& flat) {
  std::vector<std::array<T, N>> values(flat.size() / N);
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t k = 0; k < N; ++k) values[i][k] = flat[i * N + k];
  return values;
}

template <typename Enum>
std::vector<Enum> as_enums(const std::vector<std::uint8_t>& bytes) {
  std::vector<Enum> values(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) values[i] = static_cast<Enum>(bytes[i]);
  return values;
}

std::string join_lines(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : "\n") + n;
  return text;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> names;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) names.push_back(line);
  return names;
}

template <int Dim>
void write_contents(h5::Writer& w, const ParticleMesh<Dim>& mesh, double time, long step, SnapshotContent content) {
  const Nodes<Dim>& n = mesh.nodes;
  const std::size_t nn = n.size(), ne = mesh.elements.size();
  // Attributes first: HDF5 places them in the root group's header either way, but a fixed
  // order of creation gives a fixed file.
  w.attribute("/", "format", std::string(format_name));
  w.attribute("/", "format_version", format_version);
  w.attribute("/", "content", std::string(content == SnapshotContent::full ? "full" : "fields"));
  w.attribute("/", "dimension", static_cast<std::int64_t>(Dim));
  w.attribute("/", "step", static_cast<std::int64_t>(step));
  w.attribute("/", "time", time);
  w.attribute("/", "material_names", join_lines(mesh.material_names));

  w.write("coordinates", flatten(n.x), nn, Dim);
  w.write("connectivity", flatten(mesh.elements.nodes), ne, Dim + 1);
  w.write("velocity", flatten(n.v), nn, Dim);
  w.write("pressure", n.p, nn);
  w.write("node_material", n.material, nn);
  w.write("node_kind", as_bytes(n.kind), nn);
  w.write("free_surface", n.free_surface, nn);
  w.write("isolated", n.isolated, nn);
  w.write("element_material", mesh.elements.material, ne);
  if (content != SnapshotContent::full) return;

  w.write("x_old", flatten(n.x_old), nn, Dim);
  w.write("v_old", flatten(n.v_old), nn, Dim);
  w.write("p_old", n.p_old, nn);
  w.write("normal", flatten(n.normal), nn, Dim);
  w.write("boundary_group", as_bytes(n.group), nn);
  w.write("mesh_size", n.h, nn);
  // The scheme's history exists once the time loop has started; absent before.
  w.write("acceleration", flatten(n.a), n.a.size(), Dim);
  w.write("pressure_rate", n.p_rate, n.p_rate.size());
  const BoundaryFaces<Dim>& b = mesh.boundary;
  w.write("boundary_faces", flatten(b.nodes), b.size(), Dim);
  w.write("boundary_element", b.element, b.size());
  w.write("boundary_free_surface", b.free_surface, b.size());
}

}  // namespace

std::filesystem::path snapshot_name(long step) {
  char name[32];
  std::snprintf(name, sizeof name, "step_%06ld.h5", step);
  return std::filesystem::path("snapshots") / name;
}

template <int Dim>
SnapshotInfo write_snapshot(const std::filesystem::path& path, const ParticleMesh<Dim>& mesh, double time, long step,
                            SnapshotContent content) {
  formats::atomic_write(path, formats::Overwrite::allow, [&](const std::filesystem::path& temporary) {
    h5::Writer writer(temporary);
    write_contents<Dim>(writer, mesh, time, step, content);
    writer.close();
  });
  SnapshotInfo info;
  info.file = path.parent_path().filename() / path.filename();
  info.step = step;
  info.time = time;
  info.dimension = Dim;
  info.nodes = mesh.nodes.size();
  info.elements = mesh.elements.size();
  info.material_names = mesh.material_names;
  return info;
}

SnapshotInfo read_snapshot_info(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw formats::InputError(formats::Diagnostic{path, 0, "", "snapshot file not found"});
  try {
    h5::Reader r(path);
    if (r.text_attribute("/", "format") != format_name)
      throw formats::InputError(formats::Diagnostic{path, 0, "", "not a slidewave snapshot (no format attribute)"});
    SnapshotInfo info;
    info.file = path.parent_path().filename() / path.filename();
    info.step = static_cast<long>(r.int_attribute("/", "step"));
    info.time = r.double_attribute("/", "time");
    info.dimension = static_cast<int>(r.int_attribute("/", "dimension"));
    info.nodes = r.shape("coordinates").at(0);
    info.elements = r.shape("connectivity").at(0);
    info.material_names = split_lines(r.text_attribute("/", "material_names"));
    return info;
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw formats::InputError(formats::Diagnostic{path, 0, "", std::string("unreadable snapshot: ") + e.what()});
  }
}

template <int Dim>
ParticleMesh<Dim> read_snapshot(const std::filesystem::path& path, double& time, long& step) {
  const SnapshotInfo info = read_snapshot_info(path);
  const auto fail = [&](const std::string& message) { throw formats::InputError(formats::Diagnostic{path, 0, "", message}); };
  if (info.dimension != Dim) fail("snapshot is " + std::to_string(info.dimension) + "D, the case is " + std::to_string(Dim) + "D");
  try {
    h5::Reader r(path);
    if (r.text_attribute("/", "content") != "full") fail("not a full snapshot (a restart needs content = full)");
    ParticleMesh<Dim> mesh;
    mesh.material_names = info.material_names;
    Nodes<Dim>& n = mesh.nodes;
    constexpr auto D = static_cast<std::size_t>(Dim);
    n.x = unflatten<double, D>(r.doubles("coordinates"));
    n.v = unflatten<double, D>(r.doubles("velocity"));
    n.p = r.doubles("pressure");
    n.material = r.ints("node_material");
    n.kind = as_enums<NodeKind>(r.bytes("node_kind"));
    n.free_surface = r.bytes("free_surface");
    n.isolated = r.bytes("isolated");
    n.x_old = unflatten<double, D>(r.doubles("x_old"));
    n.v_old = unflatten<double, D>(r.doubles("v_old"));
    n.p_old = r.doubles("p_old");
    n.normal = unflatten<double, D>(r.doubles("normal"));
    n.group = as_enums<BoundaryGroup>(r.bytes("boundary_group"));
    n.h = r.doubles("mesh_size");
    n.a = unflatten<double, D>(r.doubles("acceleration"));
    n.p_rate = r.doubles("pressure_rate");
    mesh.elements.nodes = unflatten<std::int32_t, D + 1>(r.ints("connectivity"));
    mesh.elements.material = r.ints("element_material");
    mesh.boundary.nodes = unflatten<std::int32_t, D>(r.ints("boundary_faces"));
    mesh.boundary.element = r.ints("boundary_element");
    mesh.boundary.free_surface = r.bytes("boundary_free_surface");
    for (const std::size_t size : {n.v.size(), n.p.size(), n.material.size(), n.kind.size(), n.h.size(), n.x_old.size()})
      if (size != n.x.size()) fail("node arrays of different lengths (truncated or corrupt snapshot)");
    time = info.time;
    step = info.step;
    return mesh;
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(std::string("unreadable snapshot: ") + e.what());
  }
  return {};
}

template SnapshotInfo write_snapshot<2>(const std::filesystem::path&, const ParticleMesh<2>&, double, long, SnapshotContent);
template SnapshotInfo write_snapshot<3>(const std::filesystem::path&, const ParticleMesh<3>&, double, long, SnapshotContent);
template ParticleMesh<2> read_snapshot<2>(const std::filesystem::path&, double&, long&);
template ParticleMesh<3> read_snapshot<3>(const std::filesystem::path&, double&, long&);

}  // namespace slidewave::solver::output
