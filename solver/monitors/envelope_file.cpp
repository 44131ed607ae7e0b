#include "solver/monitors/envelope_file.hpp"

#include <stdexcept>

#include "solver/monitors/hdf5_io.hpp"

namespace slidewave::solver::monitors {

namespace {

struct MapField {
  const char* name;
  std::vector<double> EnvelopeMaps::*member;
  const char* units;
  const char* description;
};

// The one list of map fields: the writer and the reader both walk it.
const MapField kFields[] = {
    {"eta_max", &EnvelopeMaps::eta_max, "m", "maximum water-surface elevation"},
    {"h_max", &EnvelopeMaps::h_max, "m", "maximum water depth"},
    {"speed_max", &EnvelopeMaps::speed_max, "m s-1", "maximum water speed"},
    {"arrival_time", &EnvelopeMaps::arrival_time, "s", "first time the water depth exceeded wet_threshold"},
    {"time_of_h_max", &EnvelopeMaps::time_of_h_max, "s", "time of the maximum water depth"},
    {"initial_h", &EnvelopeMaps::initial_h, "m", "water depth of the initial state"},
    {"slide_h_max", &EnvelopeMaps::slide_h_max, "m", "maximum slide thickness"},
    {"slide_h_initial", &EnvelopeMaps::slide_h_initial, "m", "slide thickness of the initial state"},
    {"slide_h_final", &EnvelopeMaps::slide_h_final, "m", "slide thickness of the last state (deposit)"},
};

}  // namespace

void write_envelopes(const std::filesystem::path& path, const EnvelopeMaps& maps) {
  const OutputGrid& g = maps.grid;
  h5::File file;
  file.attributes = {{"west", g.west},         {"north", g.north},
                     {"cell_size", g.cell_size}, {"nx", static_cast<double>(g.nx)},
                     {"ny", static_cast<double>(g.ny)}, {"wet_threshold", maps.wet_threshold},
                     {"last_time", maps.last_time}};
  file.text_attributes = {{"coordinates", "local metric frame of build/georef.json; row 0 is the northern row"}};
  const std::vector<std::size_t> shape{static_cast<std::size_t>(g.ny), static_cast<std::size_t>(g.nx)};
  std::vector<double> bed = g.bed;
  bed.resize(g.cell_count(), kNaN);
  file.datasets.push_back({"bed", shape, std::move(bed), "m", "elevation of the rigid bed"});
  for (const auto& f : kFields) file.datasets.push_back({f.name, shape, maps.*f.member, f.units, f.description});
  h5::write(path, file);
}

EnvelopeMaps read_envelopes(const std::filesystem::path& path) {
  const h5::File file = h5::read(path);
  EnvelopeMaps maps;
  OutputGrid& g = maps.grid;
  g.west = file.attribute("west");
  g.north = file.attribute("north");
  g.cell_size = file.attribute("cell_size");
  g.nx = static_cast<int>(file.attribute("nx"));
  g.ny = static_cast<int>(file.attribute("ny"));
  maps.wet_threshold = file.attribute("wet_threshold");
  maps.last_time = file.attribute("last_time");
  auto take = [&](const char* name) {
    const h5::Dataset* d = file.find(name);
    if (!d || d->values.size() != g.cell_count())
      throw std::runtime_error(path.string() + ": dataset '" + name + "' missing or not " + std::to_string(g.ny) +
                               " x " + std::to_string(g.nx));
    return d->values;
  };
  g.bed = take("bed");
  for (const auto& f : kFields) maps.*f.member = take(f.name);
  return maps;
}

}  // namespace slidewave::solver::monitors
