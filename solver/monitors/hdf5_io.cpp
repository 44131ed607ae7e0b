#include "solver/monitors/hdf5_io.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <system_error>

#include "formats/atomic_file.hpp"
#include "solver/output/hdf5_file.hpp"

namespace slidewave::solver::monitors::h5 {

namespace {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  ~Handle() { if (id_ >= 0) close_(id_); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

std::string read_text_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return {};
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, std::string("open attribute ") + name);
  Handle type(H5Aget_type(attr), H5Tclose, "get attribute type");
  if (H5Tget_class(type) != H5T_STRING) return {};
  std::string text(H5Tget_size(type), '\0');
  Handle memtype(H5Tcopy(type), H5Tclose, "copy type");
  check(H5Aread(attr, memtype, text.data()), std::string("read attribute ") + name);
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

struct ReadContext {
  File* file;
  std::string error;
};

herr_t read_attribute(hid_t location, const char* name, const H5A_info_t*, void* data) try {
  auto* file = static_cast<File*>(data);
  Handle attr(H5Aopen(location, name, H5P_DEFAULT), H5Aclose, std::string("open attribute ") + name);
  Handle type(H5Aget_type(attr), H5Tclose, "get attribute type");
  if (H5Tget_class(type) == H5T_FLOAT || H5Tget_class(type) == H5T_INTEGER) {
    double value = 0.0;
    check(H5Aread(attr, H5T_NATIVE_DOUBLE, &value), std::string("read attribute ") + name);
    file->attributes.emplace_back(name, value);
  } else if (H5Tget_class(type) == H5T_STRING) {
    file->text_attributes.emplace_back(name, read_text_attribute(location, name));
  }
  return 0;
} catch (const std::exception&) {
  return -1;  // no exception may cross the C library
}

// The callback of H5Literate (the HDF5 1.10 form, with H5L_info_t).
herr_t read_link(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* context = static_cast<ReadContext*>(data);
  try {
    {
      Handle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose, std::string("open ") + name);
      if (H5Iget_type(object) != H5I_DATASET) return 0;
    }
    Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, std::string("open dataset ") + name);
    Handle type(H5Dget_type(set), H5Tclose, "get dataset type");
    if (H5Tget_class(type) != H5T_FLOAT && H5Tget_class(type) != H5T_INTEGER) return 0;
    Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    Dataset d;
    d.name = name;
    std::size_t count = 1;
    for (hsize_t n : dims) { d.shape.push_back(static_cast<std::size_t>(n)); count *= static_cast<std::size_t>(n); }
    d.values.resize(count);
    if (count > 0) check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.values.data()),
                         std::string("read dataset ") + name);
    d.units = read_text_attribute(set, "units");
    d.description = read_text_attribute(set, "description");
    context->file->datasets.push_back(std::move(d));
  } catch (const std::exception& e) {
    context->error = e.what();
    return -1;
  }
  return 0;
}

}  // namespace

const Dataset* File::find(const std::string& name) const {
  for (const auto& d : datasets)
    if (d.name == name) return &d;
  return nullptr;
}

double File::attribute(const std::string& name) const {
  for (const auto& [key, value] : attributes)
    if (key == name) return value;
  throw std::runtime_error("HDF5 file has no attribute '" + name + "'");
}

// Through the run outputs' writer (solver/output/hdf5_file.hpp): built in memory, written
// under a temporary name and renamed, so that a full disk leaves the previous file whole.
void write(const std::filesystem::path& path, const File& file) {
  formats::atomic_write(path, formats::Overwrite::allow, [&](const std::filesystem::path& temporary) {
    output::h5::Writer w(temporary);
    for (const auto& [name, value] : file.attributes) w.attribute("/", name, value);
    for (const auto& [name, text] : file.text_attributes) w.attribute("/", name, text);
    for (const auto& d : file.datasets) {
      if (d.shape.size() == 1)
        w.write(d.name, d.values, d.shape[0]);
      else if (d.shape.size() == 2)
        w.write(d.name, d.values, d.shape[0], d.shape[1]);
      else
        throw std::invalid_argument("h5::write: dataset " + d.name + " is neither 1D nor 2D");
      if (!d.units.empty()) w.attribute(d.name, "units", d.units);
      if (!d.description.empty()) w.attribute(d.name, "description", d.description);
    }
    w.close();
  });
}

File read(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  Handle h5(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path.string());
  File file;
  H5Aiterate2(h5, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, read_attribute, &file);
  ReadContext context{&file, {}};
  if (H5Literate(h5, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, read_link, &context) < 0)
    throw std::runtime_error(path.string() + ": " + (context.error.empty() ? "cannot list datasets" : context.error));
  return file;
}

}  // namespace slidewave::solver::monitors::h5
