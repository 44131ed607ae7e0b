#include "solver/checkpoint/checkpoint.hpp"

#include <hdf5.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>

#include <array>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"
#include "formats/fnv1a.hpp"
#include "solver/output/hdf5_file.hpp"

namespace slidewave::solver::checkpoint {

namespace fs = std::filesystem;

namespace {

// The digest of the values, in the order they are visited (formats/fnv1a.hpp).
using Digest = formats::Fnv1a64;

// Owns one HDF5 identifier.
class Id {
 public:
  Id(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5 cannot " + what);
  }
  ~Id() { release(); }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }
  // Closes now and reports whether the close (for a file: the final flush) succeeded.
  bool release() {
    if (id_ < 0) return true;
    const bool ok = close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 cannot " + what);
}

// HDF5 prints its error stack on stderr by default; here every failure becomes an exception
// with a message of ours, so the stack is silenced while a checkpoint is read or written.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// How a vector element is stored: its scalar type and how many scalars it holds.
template <typename T>
struct Layout;
template <>
struct Layout<double> {
  using Scalar = double;
  static constexpr std::size_t components = 1;
  static hid_t file_type() { return H5T_IEEE_F64LE; }
  static hid_t memory_type() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct Layout<std::int32_t> {
  using Scalar = std::int32_t;
  static constexpr std::size_t components = 1;
  static hid_t file_type() { return H5T_STD_I32LE; }
  static hid_t memory_type() { return H5T_NATIVE_INT32; }
};
template <>
struct Layout<std::uint8_t> {
  using Scalar = std::uint8_t;
  static constexpr std::size_t components = 1;
  static hid_t file_type() { return H5T_STD_U8LE; }
  static hid_t memory_type() { return H5T_NATIVE_UINT8; }
};
template <>
struct Layout<NodeKind> : Layout<std::uint8_t> {};
template <>
struct Layout<BoundaryGroup> : Layout<std::uint8_t> {};
template <typename T, std::size_t N>
struct Layout<std::array<T, N>> : Layout<T> {
  static constexpr std::size_t components = N;
};

template <typename T>
constexpr bool stored_as_bytes = std::is_trivially_copyable_v<T> &&
                                 sizeof(T) == sizeof(typename Layout<T>::Scalar) * Layout<T>::components;

// Writes what visit() shows it, feeding the digest with the same bytes the reader will see.
class Writer {
 public:
  Writer(const fs::path& path, hid_t fcpl, hid_t fapl)
      : path_(path),
        file_(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose, "create " + path.string()),
        dcpl_(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create a dataset property list"),
        gcpl_(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create a group property list") {
    check(H5Pset_obj_track_times(dcpl_, false), "disable dataset timestamps");
    check(H5Pset_obj_track_times(gcpl_, false), "disable group timestamps");
  }

  void group(const std::string& name) {
    Id g(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, gcpl_, H5P_DEFAULT), H5Gclose, "create group " + name);
  }

  template <typename T>
  void array(const std::string& name, const std::vector<T>& values) {
    static_assert(stored_as_bytes<T>);
    using L = Layout<T>;
    std::array<hsize_t, 2> dims{values.size(), L::components};
    const int rank = L::components == 1 ? 1 : 2;
    Id space(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, "create the dataspace of " + name);
    Id set(H5Dcreate2(file_, name.c_str(), L::file_type(), space, H5P_DEFAULT, dcpl_, H5P_DEFAULT), H5Dclose,
           "create dataset " + name);
    if (!values.empty())
      check(H5Dwrite(set, L::memory_type(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "write dataset " + name);
    digest_array(digest_, name, values);
  }

  void number(const std::string& name, const double& value) { attribute(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, sizeof value); }
  void integer(const std::string& name, const std::int64_t& value) { attribute(name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, sizeof value); }
  void text(const std::string& name, const std::string& value) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type");
    check(H5Tset_size(type, std::max<std::size_t>(value.size(), 1)), "size a string type");
    check(H5Tset_strpad(type, H5T_STR_NULLPAD), "pad a string type");
    Id space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
    Id attr(H5Acreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "create attribute " + name);
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    check(H5Awrite(attr, type, padded.data()), "write attribute " + name);
    digest_.add_text(name);
    digest_.add_text(value);
  }
  // The checksum itself is outside the digest.
  void checksum() {
    const std::string hex = digest_.hex();
    Digest ignored = digest_;
    text("checksum", hex);
    digest_ = ignored;
  }
  // The finished file's bytes (the file lives in memory: see write_checkpoint), then closed.
  std::vector<char> image_and_close() {
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush the checkpoint");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    if (size <= 0) throw std::runtime_error("HDF5 cannot size the checkpoint's image");
    std::vector<char> image(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file_, image.data(), image.size()) != size)
      throw std::runtime_error("HDF5 cannot copy the checkpoint's image");
    if (!file_.release()) throw std::runtime_error("HDF5 cannot close the in-memory checkpoint");
    return image;
  }

  template <typename T>
  static void digest_array(Digest& digest, const std::string& name, const std::vector<T>& values) {
    digest.add_text(name);
    const std::uint64_t size = values.size() * Layout<T>::components;
    digest.add(&size, sizeof size);
    digest.add(values.data(), values.size() * sizeof(T));
  }

 private:
  void attribute(const std::string& name, hid_t file_type, hid_t memory_type, const void* value, std::size_t size) {
    Id space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
    Id attr(H5Acreate2(file_, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "create attribute " + name);
    check(H5Awrite(attr, memory_type, value), "write attribute " + name);
    digest_.add_text(name);
    digest_.add(value, size);
  }

  fs::path path_;
  Id file_, dcpl_, gcpl_;
  Digest digest_;
};

// Reads back in the same order, with the same digest.
class Reader {
 public:
  explicit Reader(const fs::path& path)
      : path_(path), file_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path.string()) {}

  void group(const std::string&) {}

  template <typename T>
  void array(const std::string& name, std::vector<T>& values) {
    using L = Layout<T>;
    Id set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Id space(H5Dget_space(set), H5Sclose, "get the dataspace of " + name);
    const int rank = H5Sget_simple_extent_ndims(space);
    const int expected_rank = L::components == 1 ? 1 : 2;
    std::array<hsize_t, 2> dims{0, 0};
    if (rank != expected_rank || H5Sget_simple_extent_dims(space, dims.data(), nullptr) < 0 ||
        (rank == 2 && dims[1] != L::components))
      throw std::runtime_error(fmt::format("dataset {} has the wrong shape", name));
    values.resize(static_cast<std::size_t>(dims[0]));
    if (!values.empty())
      check(H5Dread(set, L::memory_type(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "read dataset " + name);
    Writer::digest_array(digest_, name, values);
  }

  void number(const std::string& name, double& value) { attribute(name, H5T_NATIVE_DOUBLE, &value, sizeof value); }
  void integer(const std::string& name, std::int64_t& value) { attribute(name, H5T_NATIVE_INT64, &value, sizeof value); }
  void text(const std::string& name, std::string& value) {
    value = raw_text(name);
    digest_.add_text(name);
    digest_.add_text(value);
  }
  std::string raw_text(const std::string& name) const {
    Id attr(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    Id type(H5Aget_type(attr), H5Tclose, "get the type of attribute " + name);
    if (H5Tget_class(type) != H5T_STRING) throw std::runtime_error("attribute " + name + " is not text");
    std::string value(H5Tget_size(type), '\0');
    check(H5Aread(attr, type, value.data()), "read attribute " + name);
    while (!value.empty() && value.back() == '\0') value.pop_back();
    return value;
  }
  bool has_attribute(const std::string& name) const { return H5Aexists(file_, name.c_str()) > 0; }
  const Digest& digest() const { return digest_; }

 private:
  void attribute(const std::string& name, hid_t memory_type, void* value, std::size_t size) {
    Id attr(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    check(H5Aread(attr, memory_type, value), "read attribute " + name);
    digest_.add_text(name);
    digest_.add(value, size);
  }

  fs::path path_;
  Id file_;
  Digest digest_;
};

// Long and size_t fields go through an int64 (the attribute type).
template <class Archive, typename T>
void integer_field(Archive& archive, const std::string& name, T& field) {
  std::int64_t value = static_cast<std::int64_t>(field);
  archive.integer(name, value);
  if constexpr (!std::is_const_v<T>) field = static_cast<T>(value);
}

// The one description of the file's contents, for writing (C const) and reading.
template <class Archive, class C>
void visit(Archive& archive, C& state) {
  auto& mesh = state.mesh;
  auto& nodes = mesh.nodes;
  archive.group("nodes");
  archive.array("nodes/x", nodes.x);
  archive.array("nodes/v", nodes.v);
  archive.array("nodes/v_old", nodes.v_old);
  archive.array("nodes/x_old", nodes.x_old);
  archive.array("nodes/normal", nodes.normal);
  archive.array("nodes/p", nodes.p);
  archive.array("nodes/p_old", nodes.p_old);
  archive.array("nodes/kind", nodes.kind);
  archive.array("nodes/group", nodes.group);
  archive.array("nodes/material", nodes.material);
  archive.array("nodes/free_surface", nodes.free_surface);
  archive.array("nodes/isolated", nodes.isolated);
  archive.array("nodes/h", nodes.h);
  archive.array("nodes/a", nodes.a);
  archive.array("nodes/p_rate", nodes.p_rate);
  archive.group("elements");
  archive.array("elements/nodes", mesh.elements.nodes);
  archive.array("elements/material", mesh.elements.material);
  archive.group("boundary");
  archive.array("boundary/nodes", mesh.boundary.nodes);
  archive.array("boundary/element", mesh.boundary.element);
  archive.array("boundary/free_surface", mesh.boundary.free_surface);

  std::size_t material_count = mesh.material_names.size();
  integer_field(archive, "material_count", material_count);
  if constexpr (!std::is_const_v<C>) mesh.material_names.resize(material_count);
  for (std::size_t m = 0; m < material_count; ++m) archive.text(fmt::format("material:{}", m), mesh.material_names[m]);

  auto& time = state.time;
  archive.number("time", time.time);
  integer_field(archive, "step", time.step);
  archive.number("dt", time.dt);
  integer_field(archive, "escaped_nodes", time.escaped_nodes);
  archive.group("run");
  archive.array("run/escaped_volume_per_material", time.escaped_volume_per_material);
  archive.number("next_snapshot_time", state.next_snapshot_time);
  integer_field(archive, "snapshots_written", state.snapshots_written);
  archive.number("next_checkpoint_time", state.next_checkpoint_time);

  std::size_t columns = state.monitors.size();
  integer_field(archive, "monitor_columns", columns);
  if constexpr (!std::is_const_v<C>) state.monitors.resize(columns);
  archive.group("monitors");
  for (std::size_t c = 0; c < columns; ++c) {
    auto& column = state.monitors[c];
    archive.text(fmt::format("monitor:{}:name", c), column.name);
    archive.text(fmt::format("monitor:{}:units", c), column.units);
    archive.text(fmt::format("monitor:{}:description", c), column.description);
    archive.array(fmt::format("monitors/column_{:06d}", c), column.values);
  }

  std::int64_t has_envelopes = state.envelopes.has_value() ? 1 : 0;
  archive.integer("envelopes", has_envelopes);
  if constexpr (!std::is_const_v<C>)
    if (has_envelopes) state.envelopes.emplace();
  if (has_envelopes) {
    auto& e = *state.envelopes;
    auto& maps = e.maps;
    archive.group("envelopes");
    archive.number("envelopes:west", maps.grid.west);
    archive.number("envelopes:north", maps.grid.north);
    archive.number("envelopes:cell_size", maps.grid.cell_size);
    integer_field(archive, "envelopes:nx", maps.grid.nx);
    integer_field(archive, "envelopes:ny", maps.grid.ny);
    archive.number("envelopes:wet_threshold", maps.wet_threshold);
    archive.number("envelopes:last_time", maps.last_time);
    integer_field(archive, "envelopes:initial_state_seen", e.initial_state_seen);
    archive.array("envelopes/bed", maps.grid.bed);
    archive.array("envelopes/eta_max", maps.eta_max);
    archive.array("envelopes/h_max", maps.h_max);
    archive.array("envelopes/speed_max", maps.speed_max);
    archive.array("envelopes/arrival_time", maps.arrival_time);
    archive.array("envelopes/time_of_h_max", maps.time_of_h_max);
    archive.array("envelopes/initial_h", maps.initial_h);
    archive.array("envelopes/slide_h_max", maps.slide_h_max);
    archive.array("envelopes/slide_h_initial", maps.slide_h_initial);
    archive.array("envelopes/slide_h_final", maps.slide_h_final);
  }
}

formats::InputError refused(const fs::path& path, const std::string& message) {
  return formats::InputError(formats::Diagnostic{path, 0, "", message});
}

// Node arrays of one length, connectivity inside it: a checksum only proves that the file
// is what was written, this proves that what was written is a mesh.
template <int Dim>
void check_consistent(const fs::path& path, const Checkpoint<Dim>& state) {
  const auto& nodes = state.mesh.nodes;
  const std::size_t n = nodes.size();
  const std::size_t sizes[] = {nodes.v.size(), nodes.v_old.size(), nodes.x_old.size(), nodes.normal.size(),
                               nodes.p.size(), nodes.p_old.size(), nodes.kind.size(), nodes.group.size(),
                               nodes.material.size(), nodes.free_surface.size(), nodes.isolated.size(),
                               nodes.h.size(), nodes.a.size(), nodes.p_rate.size()};
  for (std::size_t size : sizes)
    if (size != n) throw refused(path, fmt::format("inconsistent checkpoint: node arrays of {} and {} entries", n, size));
  const auto inside = [n](std::int32_t node) { return node >= 0 && static_cast<std::size_t>(node) < n; };
  for (const auto& element : state.mesh.elements.nodes)
    for (auto node : element)
      if (!inside(node)) throw refused(path, fmt::format("inconsistent checkpoint: element node {} of {} nodes", node, n));
  for (const auto& face : state.mesh.boundary.nodes)
    for (auto node : face)
      if (!inside(node)) throw refused(path, fmt::format("inconsistent checkpoint: face node {} of {} nodes", node, n));
  if (state.mesh.elements.material.size() != state.mesh.elements.size())
    throw refused(path, "inconsistent checkpoint: element materials and elements differ in number");
  for (const auto& column : state.monitors)
    if (column.values.size() != state.monitors.front().values.size())
      throw refused(path, "inconsistent checkpoint: monitor columns of different lengths");
}

// "N bytes free" for the message of a failed write: the usual cause is a full disk.
std::string free_space_note(const fs::path& folder) {
  struct statvfs info {};
  if (::statvfs(folder.c_str(), &info) != 0) return {};
  const double free_bytes = static_cast<double>(info.f_bavail) * static_cast<double>(info.f_frsize);
  return fmt::format(" ({:.3g} MB free on its device)", free_bytes / 1.0e6);
}

}  // namespace

template <int Dim>
void write_checkpoint(const fs::path& path, const Checkpoint<Dim>& state) {
  QuietHdf5Errors quiet;
  try {
    // The file is built in memory (HDF5's core driver, no backing store) and written out
    // with one write loop of ours. Why: when HDF5 itself meets a full disk half-way, its
    // library state is left damaged (a later close or the exit handler crashes, measured
    // with a file-size limit); here HDF5 never touches the disk, and a failed write(2) is
    // an ordinary error with errno.
    std::vector<char> image;
    {
      Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "create a file property list");
      check(H5Pset_obj_track_times(fcpl, false), "disable root timestamps");
      Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create a file access property list");
      check(H5Pset_fapl_core(fapl, 1 << 20, false), "select the in-memory driver");
      Writer writer(path, fcpl, fapl);
      writer.text("format", format_name);
      writer.integer("format_version", format_version);
      writer.integer("dimension", Dim);
      visit(writer, state);
      writer.checksum();
      image = writer.image_and_close();
    }
    formats::atomic_write(path, formats::Overwrite::allow,
                          [&](const fs::path& temporary) { output::h5::write_file_bytes(temporary, image); });
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    throw std::runtime_error(fmt::format("{}: cannot write the checkpoint{}: {}; the previous checkpoint, if any, is kept",
                                         path.string(), free_space_note(folder), e.what()));
  }
}

template <int Dim>
Checkpoint<Dim> read_checkpoint(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw refused(path, "no checkpoint here: run without --restart first (a checkpoint is written at the end of a run, "
                        "every [output] checkpoint_interval and on Ctrl-C / SIGTERM)");
  QuietHdf5Errors quiet;
  Checkpoint<Dim> state;
  try {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw refused(path, "not an HDF5 file: not a slidewave checkpoint, or truncated");
    Reader reader(path);
    if (!reader.has_attribute("format") || reader.raw_text("format") != format_name)
      throw refused(path, "not a slidewave checkpoint (no format attribute \"slidewave checkpoint\")");
    std::string format;
    std::int64_t version = 0, dimension = 0;
    reader.text("format", format);
    reader.integer("format_version", version);
    if (version != format_version)
      throw refused(path, fmt::format("checkpoint format version {}, this slidewave reads version {}", version, format_version));
    reader.integer("dimension", dimension);
    if (dimension != Dim)
      throw refused(path, fmt::format("checkpoint of a {}D run, the case is {}D", dimension, Dim));
    visit(reader, state);
    const std::string expected = reader.raw_text("checksum");
    if (expected != reader.digest().hex())
      throw refused(path, fmt::format("corrupt checkpoint: its contents give checksum {}, it was written with {}; "
                                      "restart from a copy or run again without --restart",
                                      reader.digest().hex(), expected));
  } catch (const formats::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw refused(path, fmt::format("cannot read the checkpoint (truncated or corrupt file?): {}", e.what()));
  }
  check_consistent(path, state);
  return state;
}

template void write_checkpoint<2>(const fs::path&, const Checkpoint<2>&);
template void write_checkpoint<3>(const fs::path&, const Checkpoint<3>&);
template Checkpoint<2> read_checkpoint<2>(const fs::path&);
template Checkpoint<3> read_checkpoint<3>(const fs::path&);

}  // namespace slidewave::solver::checkpoint
