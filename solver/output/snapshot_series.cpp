#include "solver/output/snapshot_series.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "formats/atomic_file.hpp"

namespace slidewave::solver::output {

SnapshotSeries::SnapshotSeries(std::filesystem::path run_dir) : run_dir_(std::move(run_dir)) {}

template <int Dim>
const SnapshotInfo& SnapshotSeries::write(const ParticleMesh<Dim>& mesh, double time, long step, SnapshotContent content) {
  const auto relative = snapshot_name(step);
  SnapshotInfo info = write_snapshot<Dim>(run_dir_ / relative, mesh, time, step, content);
  info.file = relative;
  // A step written twice (a retried output) replaces its entry.
  std::erase_if(snapshots_, [&](const SnapshotInfo& s) { return s.step >= step; });
  snapshots_.push_back(std::move(info));
  write_index();
  return snapshots_.back();
}

void SnapshotSeries::resume(long last_step) {
  snapshots_.clear();
  const auto folder = run_dir_ / "snapshots";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(folder))
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      const auto name = entry.path().filename().string();
      if (name.starts_with("step_") && entry.path().extension() == ".h5") files.push_back(entry.path());
    }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    SnapshotInfo info = read_snapshot_info(file);
    if (info.step > last_step) {
      std::filesystem::remove(file);
      continue;
    }
    info.file = snapshot_name(info.step);
    snapshots_.push_back(std::move(info));
  }
  std::sort(snapshots_.begin(), snapshots_.end(), [](const SnapshotInfo& a, const SnapshotInfo& b) { return a.step < b.step; });
  write_index();
}

void SnapshotSeries::write_index() const {
  const std::string text = xdmf_text(snapshots_);
  formats::atomic_write(xdmf_path(), formats::Overwrite::allow, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

namespace {

// Shortest text that reads back as the same double (XDMF times must match the files').
std::string exact(double value) {
  char text[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

void data_item(std::ostringstream& x, const std::string& dims, const char* number_type, int precision, const std::string& h5_path) {
  x << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision
    << "\" Format=\"HDF\">" << h5_path << "</DataItem>\n";
}

void attribute(std::ostringstream& x, const SnapshotInfo& s, const std::string& name, const char* type, bool on_nodes,
               const char* number_type, int precision, int components) {
  std::string dims = std::to_string(on_nodes ? s.nodes : s.elements);
  if (components > 0) dims.append(" ").append(std::to_string(components));
  x << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"" << (on_nodes ? "Node" : "Cell")
    << "\">\n";
  data_item(x, dims, number_type, precision, s.file.generic_string().append(":/").append(name));
  x << "        </Attribute>\n";
}

}  // namespace

std::string xdmf_text(const std::vector<SnapshotInfo>& snapshots) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"slidewave\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snapshots) {
    const std::string file = s.file.generic_string();
    const bool three = s.dimension == 3;
    x << "      <Grid Name=\"step_" << s.step << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << exact(s.time) << "\"/>\n"
      << "        <Topology TopologyType=\"" << (three ? "Tetrahedron" : "Triangle") << "\" NumberOfElements=\"" << s.elements
      << "\">\n";
    data_item(x, std::to_string(s.elements) + " " + std::to_string(s.dimension + 1), "Int", 4, file + ":/connectivity");
    x << "        </Topology>\n"
      << "        <Geometry GeometryType=\"" << (three ? "XYZ" : "XY") << "\">\n";
    data_item(x, std::to_string(s.nodes) + " " + std::to_string(s.dimension), "Float", 8, file + ":/coordinates");
    x << "        </Geometry>\n";
    attribute(x, s, "velocity", "Vector", true, "Float", 8, s.dimension);
    attribute(x, s, "pressure", "Scalar", true, "Float", 8, 0);
    attribute(x, s, "node_material", "Scalar", true, "Int", 4, 0);
    attribute(x, s, "node_kind", "Scalar", true, "UChar", 1, 0);
    attribute(x, s, "free_surface", "Scalar", true, "UChar", 1, 0);
    attribute(x, s, "isolated", "Scalar", true, "UChar", 1, 0);
    attribute(x, s, "element_material", "Scalar", false, "Int", 4, 0);
    x << "      </Grid>\n";
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

template const SnapshotInfo& SnapshotSeries::write<2>(const ParticleMesh<2>&, double, long, SnapshotContent);
template const SnapshotInfo& SnapshotSeries::write<3>(const ParticleMesh<3>&, double, long, SnapshotContent);

}  // namespace slidewave::solver::output
