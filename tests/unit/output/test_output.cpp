#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "formats/errors.hpp"
#include "sample_meshes.hpp"
#include "solver/output/hdf5_file.hpp"
#include "solver/monitors/monitor_table.hpp"
#include "solver/output/snapshot_series.hpp"

namespace slidewave {
namespace {

namespace out = solver::output;
namespace mon = solver::monitors;

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("slidewave_test_output_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file below `dir`, relative, sorted: to compare two folders and to find leftovers.
std::vector<std::string> files_below(const std::filesystem::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

void expect_same_folders(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto files = files_below(a);
  ASSERT_EQ(files, files_below(b));
  for (const auto& f : files) EXPECT_TRUE(bytes_of(a / f) == bytes_of(b / f)) << f << " differs between two identical writes";
}

TEST(Snapshot, TwoIdenticalWritesGiveIdenticalBytes) {
  const auto dir = fresh_dir("identical");
  const auto mesh = test::sample_mesh<3>(5, 3);
  for (const auto content : {out::SnapshotContent::fields, out::SnapshotContent::full}) {
    out::write_snapshot<3>(dir / "a.h5", mesh, 0.25, 17, content);
    // HDF5 timestamps objects to the second unless told not to: let a second pass so that
    // a timestamp would show.
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    out::write_snapshot<3>(dir / "b.h5", mesh, 0.25, 17, content);
    EXPECT_TRUE(bytes_of(dir / "a.h5") == bytes_of(dir / "b.h5"));
  }
  EXPECT_EQ(files_below(dir), (std::vector<std::string>{"a.h5", "b.h5"})) << "no temporary left behind";
}

template <int Dim>
void expect_full_round_trip() {
  const auto dir = fresh_dir("round_trip_" + std::to_string(Dim));
  const auto mesh = test::sample_mesh<Dim>(5, 9);
  out::write_snapshot<Dim>(dir / "s.h5", mesh, 1.5, 42, out::SnapshotContent::full);
  double time = 0.0;
  long step = 0;
  const auto back = out::read_snapshot<Dim>(dir / "s.h5", time, step);
  EXPECT_EQ(time, 1.5);
  EXPECT_EQ(step, 42);
  const auto& a = mesh.nodes;
  const auto& b = back.nodes;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.x_old, b.x_old);
  EXPECT_EQ(a.v_old, b.v_old);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.p_old, b.p_old);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.material, b.material);
  EXPECT_EQ(a.free_surface, b.free_surface);
  EXPECT_EQ(a.isolated, b.isolated);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.p_rate, b.p_rate);
  EXPECT_EQ(mesh.elements.nodes, back.elements.nodes);
  EXPECT_EQ(mesh.elements.material, back.elements.material);
  EXPECT_EQ(mesh.boundary.nodes, back.boundary.nodes);
  EXPECT_EQ(mesh.boundary.element, back.boundary.element);
  EXPECT_EQ(mesh.boundary.free_surface, back.boundary.free_surface);
  EXPECT_EQ(mesh.material_names, back.material_names);
}

TEST(Snapshot, FullSnapshotReadsBackEveryArray2D) { expect_full_round_trip<2>(); }
TEST(Snapshot, FullSnapshotReadsBackEveryArray3D) { expect_full_round_trip<3>(); }

TEST(Snapshot, RestartRefusesFieldsOnlyOrCorruptFiles) {
  const auto dir = fresh_dir("refuse");
  const auto mesh = test::sample_mesh<2>(4, 1);
  out::write_snapshot<2>(dir / "fields.h5", mesh, 0.0, 0);
  double t;
  long s;
  EXPECT_THROW(out::read_snapshot<2>(dir / "fields.h5", t, s), formats::InputError);
  out::write_snapshot<2>(dir / "full.h5", mesh, 0.0, 0, out::SnapshotContent::full);
  EXPECT_THROW(out::read_snapshot<3>(dir / "full.h5", t, s), formats::InputError) << "wrong dimension";
  const std::string bytes = bytes_of(dir / "full.h5");
  std::ofstream(dir / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    out::read_snapshot<2>(dir / "truncated.h5", t, s);
    FAIL() << "a truncated snapshot was accepted";
  } catch (const formats::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.h5"), std::string::npos) << e.what();
  }
}

// What ParaView's XDMF reader relies on, checked without ParaView: well-formed nesting,
// every DataItem's Dimensions equal to the shape of the HDF5 dataset it points to, paths
// relative to the .xdmf, times increasing and equal to each file's time attribute.
void check_xdmf_against_files(const std::filesystem::path& xdmf) {
  const std::string text = bytes_of(xdmf);
  ASSERT_TRUE(text.starts_with("<?xml version=\"1.0\""));
  // Nesting: each opening tag closed in order (the XDMF has no comments or CDATA).
  std::vector<std::string> stack;
  const std::regex tag("<(/?)([A-Za-z]+)[^>]*?(/?)>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[1] == "/") {
      ASSERT_FALSE(stack.empty()) << "unbalanced </" << m[2] << ">";
      ASSERT_EQ(stack.back(), m[2].str());
      stack.pop_back();
    } else if (m[3] != "/") {
      stack.push_back(m[2]);
    }
  }
  EXPECT_TRUE(stack.empty());
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\" NumberType=\"(\\w+)\" Precision=\"(\\d)\" Format=\"HDF\">([^:<]+):/(\\w+)</DataItem>");
  std::size_t items = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    const auto& m = *it;
    const std::filesystem::path file = m[4].str();
    ASSERT_TRUE(file.is_relative()) << file;
    const auto h5_path = xdmf.parent_path() / file;
    ASSERT_TRUE(std::filesystem::exists(h5_path)) << h5_path;
    out::h5::Reader reader(h5_path);
    std::vector<std::size_t> dims;
    std::istringstream d(m[1].str());
    for (std::size_t v; d >> v;) dims.push_back(v);
    EXPECT_EQ(reader.shape(m[5].str()), dims) << m[4] << ":/" << m[5];
  }
  EXPECT_GT(items, 0u);
  const std::regex grid("<Grid Name=\"step_(\\d+)\" GridType=\"Uniform\">\\s*<Time Value=\"([^\"]+)\"/>\\s*<Topology[^>]*>\\s*<DataItem[^>]*>([^:<]+):");
  double previous = -INFINITY;
  std::size_t grids = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), grid); it != std::sregex_iterator(); ++it, ++grids) {
    const double time = std::stod((*it)[2].str());
    EXPECT_GT(time, previous);
    previous = time;
    const auto info = out::read_snapshot_info(xdmf.parent_path() / (*it)[3].str());
    EXPECT_EQ(info.time, time) << "the XDMF time must read back as the file's time exactly";
    EXPECT_EQ(std::to_string(info.step), (*it)[1].str());
  }
  std::size_t uniform = 0;
  for (auto pos = text.find("GridType=\"Uniform\""); pos != std::string::npos; pos = text.find("GridType=\"Uniform\"", pos + 1)) ++uniform;
  EXPECT_EQ(grids, uniform) << "every grid has its time and topology";
}

template <int Dim>
void write_series(const std::filesystem::path& dir, int count) {
  out::SnapshotSeries series(dir);
  for (int k = 0; k < count; ++k) series.write<Dim>(test::sample_mesh<Dim>(4 + k, 5u + k, 0.1 * k), 0.1 * k + 1.0 / 3.0, 25 * k);
}

TEST(SnapshotSeries, XdmfMatchesTheSnapshotFiles) {
  const auto dir2 = fresh_dir("series2"), dir3 = fresh_dir("series3");
  write_series<2>(dir2, 3);
  write_series<3>(dir3, 3);
  check_xdmf_against_files(dir2 / "run.xdmf");
  check_xdmf_against_files(dir3 / "run.xdmf");
  EXPECT_EQ(files_below(dir3), (std::vector<std::string>{"run.xdmf", "snapshots/step_000000.h5", "snapshots/step_000025.h5",
                                                         "snapshots/step_000050.h5"}));
}

TEST(SnapshotSeries, TwoIdenticalRunsGiveIdenticalFiles) {
  const auto a = fresh_dir("run_a"), b = fresh_dir("run_b");
  write_series<3>(a, 3);
  write_series<3>(b, 3);
  expect_same_folders(a, b);
}

TEST(SnapshotSeries, ResumeDropsSnapshotsPastTheCheckpointAndContinuesIdentically) {
  const auto straight = fresh_dir("straight"), resumed = fresh_dir("resumed");
  write_series<2>(straight, 4);
  write_series<2>(resumed, 3);  // steps 0, 25, 50; the "checkpoint" was at step 25
  out::SnapshotSeries series(resumed);
  series.resume(25);
  EXPECT_EQ(series.snapshots().size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(resumed / "snapshots/step_000050.h5"));
  for (int k = 2; k < 4; ++k) series.write<2>(test::sample_mesh<2>(4 + k, 5u + k, 0.1 * k), 0.1 * k + 1.0 / 3.0, 25 * k);
  expect_same_folders(straight, resumed);
}

TEST(MonitorTable, ColumnsRowsUnitsAndChunkedLayout) {
  const auto dir = fresh_dir("monitors");
  mon::MonitorTable m;
  EXPECT_EQ(m.add_column({"time", "s", "simulated time"}), 0u);
  m.add_columns({{"volume.water", "m3", "volume of water elements"}, {"probe.P1.eta", "m", "water surface at P1"}});
  EXPECT_THROW(m.add_column({"time", "s", "again"}), std::invalid_argument) << "a column declared twice";
  EXPECT_THROW(m.add_column({"a/b", "1", ""}), std::invalid_argument) << "'/' would make an HDF5 group";
  m.append_row({0.1, 2.0, std::numeric_limits<double>::quiet_NaN()});
  m.append_row({0.2, 2.1, 6.0});
  m.append_row({0.3, 2.5, 7.0});
  EXPECT_THROW(m.add_column({"late", "1", ""}), std::logic_error) << "columns come before rows";
  m.write(dir / "monitors.h5");
  const auto back = mon::MonitorTable::read(dir / "monitors.h5");
  ASSERT_EQ(back.rows(), 3u);
  ASSERT_EQ(back.columns().size(), 3u);
  EXPECT_EQ(back.columns()[1].name, "volume.water") << "columns keep their creation order";
  EXPECT_EQ(back.columns()[1].units, "m3");
  EXPECT_EQ(back.columns()[2].description, "water surface at P1");
  EXPECT_EQ(back.values("time"), (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_TRUE(std::isnan(back.values("probe.P1.eta")[0]));
  EXPECT_EQ(back.values("probe.P1.eta")[2], 7.0);
  // Chunked with unlimited size, so that tools can extend it.
  hsize_t dims[1], max_dims[1];
  out::h5::Reader r(dir / "monitors.h5");
  EXPECT_EQ(r.text_attribute("/", "format"), "slidewave monitors");
  out::h5::Id set(H5Dopen2(r.id(), "time", H5P_DEFAULT), H5Dclose, "open time");
  out::h5::Id space(H5Dget_space(set), H5Sclose, "space");
  H5Sget_simple_extent_dims(space, dims, max_dims);
  EXPECT_EQ(dims[0], 3u);
  EXPECT_EQ(max_dims[0], H5S_UNLIMITED);
  EXPECT_THROW(m.append_row({1.0}), std::invalid_argument);
}

TEST(MonitorTable, RestartFromACheckpointWritesTheSameBytes) {
  const auto dir = fresh_dir("monitor_restart");
  const auto fill = [](mon::MonitorTable& m, int from, int to) {
    for (int step = from; step < to; ++step) m.append_row({step * 1e-3, 1.0 + std::sin(step), static_cast<double>(step % 7)});
  };
  mon::MonitorTable straight;
  for (const char* name : {"time", "volume.water", "iterations"}) straight.add_column({name, "1", ""});
  fill(straight, 0, 3000);
  straight.write(dir / "straight.h5");
  // A run that wrote its monitors at step 2000 and was killed at step 2500, restarted from
  // the rows of step 1500.
  mon::MonitorTable killed;
  for (const char* name : {"time", "volume.water", "iterations"}) killed.add_column({name, "1", ""});
  fill(killed, 0, 2000);
  killed.write(dir / "restarted.h5");
  auto restarted = mon::MonitorTable::read(dir / "restarted.h5");
  restarted.truncate(1500);
  fill(restarted, 1500, 3000);
  restarted.write(dir / "restarted.h5");
  EXPECT_TRUE(bytes_of(dir / "straight.h5") == bytes_of(dir / "restarted.h5"));
}

TEST(MonitorTable, CorruptFilesAreRefusedWithTheirName) {
  const auto dir = fresh_dir("monitor_corrupt");
  mon::MonitorTable m;
  m.add_column({"time", "s", ""});
  for (int i = 0; i < 100; ++i) m.append_row({i * 0.1});
  m.write(dir / "monitors.h5");
  const std::string bytes = bytes_of(dir / "monitors.h5");
  std::ofstream(dir / "cut.h5", std::ios::binary) << bytes.substr(0, bytes.size() - 500);
  EXPECT_THROW(mon::MonitorTable::read(dir / "cut.h5"), formats::InputError);
  EXPECT_THROW(mon::MonitorTable::read(dir / "absent.h5"), formats::InputError);
}

}  // namespace
}  // namespace slidewave
