// The case-file reader. Two ideas shape it:
//  - every problem is collected (Problems), never thrown on the spot, so that a user fixes a
//    case in one round instead of one error per run;
//  - a Table remembers which keys the reader asked it for: whatever else it holds is an
//    unknown key, and the keys asked for are the did-you-mean candidates. The schema is thus
//    the reading code itself, and cannot drift from a separate list of keys.
#include "formats/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml.hpp>

#include "formats/errors.hpp"

namespace slidewave::formats {

namespace fs = std::filesystem;

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the Wagner-Fischer table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  auto lower = [](std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  // Close enough to be a typo: a third of the word's letters wrong, at least 2 for short
  // words, never the whole word ("x" is not a misspelling of "y").
  const std::size_t allowed = std::max<std::size_t>(2, word.size() / 3);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(lower(word), lower(candidate));
    if (d < best_distance && d < std::max(word.size(), candidate.size())) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

std::string_view to_string(MaterialModel model) {
  switch (model) {
    case MaterialModel::newtonian: return "newtonian";
    case MaterialModel::bingham: return "bingham";
    case MaterialModel::frictional_viscoplastic: return "frictional_viscoplastic";
  }
  return "?";
}

namespace {

// ---------------------------------------------------------------------------------------
// Collecting problems

class Problems {
 public:
  explicit Problems(fs::path file) : file_(std::move(file)) {}
  void add(int line, std::string key, std::string message) {
    list_.push_back(Diagnostic{file_, line, std::move(key), std::move(message)});
  }
  bool empty() const { return list_.empty(); }
  // A misspelt key also makes the right one "missing": the did-you-mean says it all, so the
  // missing-key report is dropped.
  void drop_missing(const std::string& key) {
    std::erase_if(list_, [&](const Diagnostic& d) { return d.key == key && d.message.rfind("missing (required)", 0) == 0; });
  }
  std::vector<Diagnostic> sorted() const {
    auto list = list_;
    std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.line < b.line; });
    return list;
  }

 private:
  fs::path file_;
  std::vector<Diagnostic> list_;
};

int line_of(const toml::value& v) { return static_cast<int>(v.location().line()); }

std::string type_name(const toml::value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return "a boolean";
    case toml::value_t::integer: return "an integer";
    case toml::value_t::floating: return "a float";
    case toml::value_t::string: return "a string";
    case toml::value_t::array: return "an array";
    case toml::value_t::table: return "a table";
    case toml::value_t::offset_datetime:
    case toml::value_t::local_datetime:
    case toml::value_t::local_date:
    case toml::value_t::local_time: return "a date/time";
    default: return "nothing";
  }
}

std::string shown(const toml::value& v) {
  if (v.is_string()) return fmt::format("\"{}\"", v.as_string().str);
  if (v.is_integer()) return std::to_string(v.as_integer());
  if (v.is_floating()) return fmt::format("{}", v.as_floating());
  return type_name(v);
}

// An interval of allowed values, with the wording of the message when outside.
struct Range {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_inclusive = true, max_inclusive = true;
  bool contains(double x) const {
    return (min_inclusive ? x >= min : x > min) && (max_inclusive ? x <= max : x < max);
  }
  std::string describe() const {
    const bool has_min = min != -HUGE_VAL, has_max = max != HUGE_VAL;
    if (has_min && has_max)
      return fmt::format("must be {} {} and {} {}", min_inclusive ? ">=" : ">", min, max_inclusive ? "<=" : "<", max);
    if (has_min) return fmt::format("must be {} {}", min_inclusive ? ">=" : ">", min);
    if (has_max) return fmt::format("must be {} {}", max_inclusive ? "<=" : "<", max);
    return "";
  }
};
const Range any_number{};
const Range positive{0.0, HUGE_VAL, false, true};
const Range non_negative{0.0, HUGE_VAL, true, true};
const Range angle_below_90{0.0, 90.0, true, false};  // friction angles: tan(90 deg) is infinite

// ---------------------------------------------------------------------------------------
// Reading one TOML table

class Table {
 public:
  Table(const toml::value& table, std::string path, Problems& problems)
      : table_(&table), path_(std::move(path)), problems_(&problems) {}

  const std::string& path() const { return path_; }
  int line() const { return line_of(*table_); }
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  Problems& problems() const { return *problems_; }

  // The raw value, or nullptr; marks `key` as known either way.
  const toml::value* find(const std::string& key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
    const auto& t = table_->as_table();
    const auto it = t.find(key);
    return it == t.end() ? nullptr : &it->second;
  }
  bool has(const std::string& key) {
    return find(key) != nullptr;
  }

  void missing(const std::string& key, std::string_view what) {
    problems_->add(line(), key_path(key), fmt::format("missing (required): {}", what));
  }
  void wrong(const toml::value& v, const std::string& key, std::string_view message) {
    problems_->add(line_of(v), key_path(key), std::string(message));
  }

  std::optional<double> number(const std::string& key, const Range& range = any_number) {
    const toml::value* v = find(key);
    if (!v) return std::nullopt;
    return to_number(*v, key_path(key), range);
  }
  double number(const std::string& key, double fallback, const Range& range) {
    return number(key, range).value_or(fallback);
  }
  std::optional<double> required_number(const std::string& key, const Range& range, std::string_view what) {
    if (!has(key)) {
      missing(key, what);
      return std::nullopt;
    }
    return number(key, range);
  }

  std::optional<int> integer(const std::string& key, const Range& range = any_number) {
    const toml::value* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_integer()) {
      wrong(*v, key, fmt::format("must be an integer (got {})", type_name(*v)));
      return std::nullopt;
    }
    const auto x = v->as_integer();
    if (!range.contains(static_cast<double>(x)) || x > 1000000000 || x < -1000000000) {
      wrong(*v, key, fmt::format("{} (got {})", range.describe(), x));
      return std::nullopt;
    }
    return static_cast<int>(x);
  }

  std::optional<std::string> string(const std::string& key) {
    const toml::value* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) {
      wrong(*v, key, fmt::format("must be a string (got {})", type_name(*v)));
      return std::nullopt;
    }
    return v->as_string().str;
  }
  std::optional<std::string> required_string(const std::string& key, std::string_view what) {
    if (!has(key)) {
      missing(key, what);
      return std::nullopt;
    }
    return string(key);
  }

  // A string naming an existing file, resolved against the case file's folder.
  std::optional<fs::path> existing_file(const std::string& key, const fs::path& base) {
    const toml::value* v = find(key);
    const auto text = string(key);
    if (!text) return std::nullopt;
    if (text->empty()) {
      wrong(*v, key, "must name a file (got an empty string)");
      return std::nullopt;
    }
    const fs::path resolved = (base / fs::path(*text)).lexically_normal();
    std::error_code ec;
    if (!fs::exists(resolved, ec)) {
      wrong(*v, key, fmt::format("file not found: {} (relative paths start at the case file's folder)", resolved.string()));
      return std::nullopt;
    }
    if (!fs::is_regular_file(resolved, ec)) {
      wrong(*v, key, fmt::format("not a regular file: {}", resolved.string()));
      return std::nullopt;
    }
    return resolved;
  }

  // An array of numbers whose length is one of `sizes`.
  std::optional<std::vector<double>> numbers(const std::string& key, std::vector<std::size_t> sizes) {
    const toml::value* v = find(key);
    if (!v) return std::nullopt;
    return to_numbers(*v, key_path(key), sizes);
  }

  std::optional<Table> table(const std::string& key) {
    const toml::value* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_table()) {
      wrong(*v, key, fmt::format("must be a table ([{}]) (got {})", key_path(key), type_name(*v)));
      return std::nullopt;
    }
    return Table(*v, key_path(key), *problems_);
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : table_->as_table()) out.push_back(k);
    std::sort(out.begin(), out.end());
    return out;
  }

  // Everything this table holds that was never asked for is an unknown key.
  void reject_unknown_keys() {
    for (const auto& key : keys()) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      const toml::value& v = table_->as_table().at(key);
      const std::string suggestion = closest_match(key, known_);
      std::string message = "unknown key";
      if (!suggestion.empty()) {
        message += fmt::format("; did you mean '{}'?", suggestion);
        problems_->drop_missing(key_path(suggestion));
      }
      else if (!known_.empty())
        message += fmt::format(" (known here: {})", fmt::join(known_, ", "));
      problems_->add(line_of(v), key_path(key), message);
    }
  }

  std::optional<double> to_number(const toml::value& v, const std::string& full_key, const Range& range) {
    double x = 0.0;
    if (v.is_floating())
      x = v.as_floating();
    else if (v.is_integer())
      x = static_cast<double>(v.as_integer());
    else {
      problems_->add(line_of(v), full_key, fmt::format("must be a number (got {})", type_name(v)));
      return std::nullopt;
    }
    if (!std::isfinite(x)) {
      problems_->add(line_of(v), full_key, fmt::format("must be a finite number (got {})", shown(v)));
      return std::nullopt;
    }
    if (!range.contains(x)) {
      problems_->add(line_of(v), full_key, fmt::format("{} (got {})", range.describe(), shown(v)));
      return std::nullopt;
    }
    return x;
  }

  std::optional<std::vector<double>> to_numbers(const toml::value& v, const std::string& full_key,
                                                const std::vector<std::size_t>& sizes) {
    const std::string expected = fmt::format("an array of {} numbers", fmt::join(sizes, " or "));
    if (!v.is_array()) {
      problems_->add(line_of(v), full_key, fmt::format("must be {} (got {})", expected, type_name(v)));
      return std::nullopt;
    }
    const auto& array = v.as_array();
    if (std::find(sizes.begin(), sizes.end(), array.size()) == sizes.end()) {
      problems_->add(line_of(v), full_key, fmt::format("must be {} (got {} element{})", expected, array.size(),
                                                       array.size() == 1 ? "" : "s"));
      return std::nullopt;
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < array.size(); ++i) {
      const auto x = to_number(array[i], fmt::format("{}[{}]", full_key, i), any_number);
      if (!x) return std::nullopt;
      out.push_back(*x);
    }
    return out;
  }

 private:
  const toml::value* table_;
  std::string path_;
  Problems* problems_;
  std::vector<std::string> known_;
};

// ---------------------------------------------------------------------------------------
// The file before TOML: empty, binary or not UTF-8 get a plain message, not a parser dump.

struct Position {
  int line = 1, column = 1;
};

Position position_of(const std::string& text, std::size_t offset) {
  Position p;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

// Offset of the first byte that is not part of valid UTF-8, or npos.
std::size_t first_invalid_utf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = 0;
    if (c < 0x80) length = 1;
    else if ((c & 0xE0) == 0xC0 && c >= 0xC2) length = 2;
    else if ((c & 0xF0) == 0xE0) length = 3;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4) length = 4;
    else return i;
    if (i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k)
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return i;
    i += length;
  }
  return std::string::npos;
}

std::string read_text(const fs::path& file, const fs::path& shown_as) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(Diagnostic{shown_as, 0, "", "no such file"});
  if (!fs::is_regular_file(file, ec)) throw InputError(Diagnostic{shown_as, 0, "", "not a regular file"});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(Diagnostic{shown_as, 0, "", "cannot be opened for reading"});
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(Diagnostic{shown_as, 0, "", "the file is empty; a case needs at least [case], [terrain] or "
                                                  "[geometry], [materials], [parts] and [solver] (see docs/case-file.md)"});
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const Position p = position_of(text, nul);
    throw InputError(Diagnostic{shown_as, p.line, "",
                                fmt::format("not a text file (a NUL byte at line {}, column {}): a case file is TOML text "
                                            "in UTF-8; is this a raster or a binary file given in its place?",
                                            p.line, p.column)});
  }
  if (const auto bad = first_invalid_utf8(text); bad != std::string::npos) {
    const Position p = position_of(text, bad);
    throw InputError(Diagnostic{shown_as, p.line, "",
                                fmt::format("not UTF-8 text (byte 0x{:02X} at line {}, column {}); save the case file as UTF-8",
                                            static_cast<unsigned char>(text[bad]), p.line, p.column)});
  }
  return text;
}

// toml11's syntax errors are multi-line ASCII art; keep its one-line reason and the hint.
Diagnostic syntax_problem(const toml::syntax_error& e, const fs::path& shown_as) {
  std::istringstream lines(e.what());
  std::string line, reason, hint;
  while (std::getline(lines, line)) {
    if (reason.empty() && line.rfind("[error]", 0) == 0) {
      reason = line.substr(7);
      // "toml::parse_key_value_pair: missing value ..." -> "missing value ..."
      if (const auto colon = reason.find(": "); colon != std::string::npos && reason.find("::") < colon)
        reason = reason.substr(colon + 2);
    } else if (hint.empty()) {
      if (const auto at = line.find("^--- "); at != std::string::npos) hint = line.substr(at + 5);
    }
  }
  while (!reason.empty() && reason.front() == ' ') reason.erase(reason.begin());
  const auto location = e.location();
  const std::string source_line = location.line_str();
  std::string key;
  if (const auto equals = source_line.find('='); equals != std::string::npos) {
    key = source_line.substr(0, equals);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
  }
  std::string message = "TOML syntax error: " + (reason.empty() ? std::string("invalid TOML") : reason);
  if (!hint.empty() && hint != "here") message += " (" + hint + ")";
  return Diagnostic{shown_as, static_cast<int>(location.line()), key, message};
}

// ---------------------------------------------------------------------------------------
// The sections

std::array<double, 2> to_array2(const std::vector<double>& v) { return {v[0], v[1]}; }

void read_case(Table& top, CaseConfig& config) {
  auto table = top.table("case");
  if (!table) {
    if (!top.has("case")) top.problems().add(0, "case", "missing (required): the [case] section with at least name = \"...\"");
    return;
  }
  if (auto name = table->required_string("name", "a short name of the case, used in output metadata")) {
    if (name->empty()) table->wrong(*table->find("name"), "name", "must not be empty");
    config.info.name = *name;
  }
  config.info.description = table->string("description").value_or("");
  table->reject_unknown_keys();
}

void read_terrain(Table& table, CaseConfig& config) {
  TerrainSection terrain;
  const fs::path& base = config.case_dir;
  if (!table.has("dem")) table.missing("dem", "the DEM raster (GeoTIFF or any GDAL raster)");
  if (auto dem = table.existing_file("dem", base)) terrain.dem = *dem;
  const bool has_surface = table.has("failure_surface"), has_thickness = table.has("slide_thickness");
  if (has_surface && has_thickness)
    table.wrong(*table.find("slide_thickness"), "slide_thickness",
                "give either failure_surface or slide_thickness, not both");
  else if (!has_surface && !has_thickness)
    table.missing("failure_surface", "failure_surface (elevation raster of the sliding surface) or slide_thickness");
  terrain.failure_surface = table.existing_file("failure_surface", base);
  terrain.slide_thickness = table.existing_file("slide_thickness", base);
  if (!table.has("aoi")) table.missing("aoi", "the area of interest [xmin, ymin, xmax, ymax] in the DEM's CRS units");
  if (auto aoi = table.numbers("aoi", {4})) {
    terrain.aoi = {(*aoi)[0], (*aoi)[1], (*aoi)[2], (*aoi)[3]};
    if (!(terrain.aoi[0] < terrain.aoi[2]) || !(terrain.aoi[1] < terrain.aoi[3]))
      table.wrong(*table.find("aoi"), "aoi", fmt::format("must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax "
                                                         "(got [{}])", fmt::join(*aoi, ", ")));
  }
  table.reject_unknown_keys();
  config.terrain = std::move(terrain);
}

void read_reservoir(Table& table, CaseConfig& config) {
  ReservoirSection reservoir;
  if (auto level = table.required_number("level", any_number, "the water level in m a.s.l.")) reservoir.level = *level;
  if (!table.has("seed")) table.missing("seed", "a point [x, y] in the lake (CRS units)");
  if (auto seed = table.numbers("seed", {2})) reservoir.seed = to_array2(*seed);
  table.reject_unknown_keys();
  config.reservoir = reservoir;
}

void read_dam(Table& table, CaseConfig& config) {
  DamSection dam;
  if (!table.has("footprint")) table.missing("footprint", "the dam footprint polygon (GeoJSON, GPKG or any OGR vector)");
  if (auto footprint = table.existing_file("footprint", config.case_dir)) dam.footprint = *footprint;
  if (auto crest = table.required_number("crest", any_number, "the crest elevation in m a.s.l.")) dam.crest = *crest;
  table.reject_unknown_keys();
  config.dam = std::move(dam);
}

void read_geometry(Table& table, CaseConfig& config) {
  GeometrySection geometry;
  if (!table.has("geo")) table.missing("geo", "a gmsh .geo file with the physical groups of the case");
  if (auto geo = table.existing_file("geo", config.case_dir)) geometry.geo = *geo;
  if (auto dimension = table.integer("dimension", Range{2, 3})) geometry.dimension = *dimension;
  table.reject_unknown_keys();
  config.geometry = std::move(geometry);
}

void read_mesh(Table& top, CaseConfig& config) {
  auto table = top.table("mesh");
  const bool terrain_case = config.terrain.has_value();
  if (!table) {
    if (terrain_case && !top.has("mesh"))
      top.problems().add(0, "mesh", "missing (required for [terrain] cases): [mesh] size = element size in m");
    return;
  }
  if (terrain_case && !table->has("size")) table->missing("size", "the element size in m");
  config.mesh.size = table->number("size", 0.0, positive);
  config.mesh.growth = table->number("growth", config.mesh.growth, Range{1.0, HUGE_VAL, true, true});
  if (auto sizes = table->table("part_size")) {
    for (const auto& group : sizes->keys())
      if (auto size = sizes->number(group, positive)) config.mesh.part_size[group] = *size;
    sizes->reject_unknown_keys();
  }
  table->reject_unknown_keys();
}

std::optional<MaterialModel> parse_model(Table& table) {
  static const std::vector<std::pair<std::string, MaterialModel>> models{
      {"newtonian", MaterialModel::newtonian},
      {"bingham", MaterialModel::bingham},
      {"frictional_viscoplastic", MaterialModel::frictional_viscoplastic}};
  const auto text = table.required_string("model", "newtonian, bingham or frictional_viscoplastic");
  if (!text) return std::nullopt;
  for (const auto& [name, model] : models)
    if (*text == name) return model;
  std::vector<std::string> names;
  for (const auto& m : models) names.push_back(m.first);
  const std::string suggestion = closest_match(*text, names);
  table.wrong(*table.find("model"), "model",
              fmt::format("unknown model \"{}\"{}; known: {}", *text,
                          suggestion.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", suggestion), fmt::join(names, ", ")));
  return std::nullopt;
}

void read_material(Table& table, const std::string& name, CaseConfig& config) {
  MaterialSection m;
  m.name = name;
  const auto model = parse_model(table);
  if (model) m.model = *model;
  if (auto x = table.required_number("density", positive, "the density in kg/m3")) m.density = *x;
  if (auto x = table.required_number("viscosity", non_negative, "the dynamic (plastic) viscosity in Pa s")) m.viscosity = *x;
  m.bulk_modulus = table.number("bulk_modulus", m.bulk_modulus, positive);
  m.regularization = table.number("regularization", m.regularization, positive);

  // Keys of one model only: a yield stress on a Newtonian fluid is a mistake, not a no-op.
  auto only_for = [&](const std::string& key, MaterialModel owner) {
    if (const toml::value* v = table.find(key); v && model && *model != owner)
      table.wrong(*v, key, fmt::format("applies to model = \"{}\" only (this material is \"{}\")", to_string(owner), to_string(*model)));
  };
  only_for("yield_stress", MaterialModel::bingham);
  only_for("cohesion", MaterialModel::frictional_viscoplastic);
  only_for("friction_angle", MaterialModel::frictional_viscoplastic);
  only_for("basal_friction_angle", MaterialModel::frictional_viscoplastic);
  only_for("basal_cohesion", MaterialModel::frictional_viscoplastic);
  only_for("basal_layer", MaterialModel::frictional_viscoplastic);
  only_for("pore_fluid", MaterialModel::frictional_viscoplastic);
  if (model == MaterialModel::bingham) {
    if (auto x = table.required_number("yield_stress", non_negative, "the Bingham yield stress in Pa")) m.yield_stress = *x;
  } else if (model == MaterialModel::frictional_viscoplastic) {
    m.cohesion = table.number("cohesion", 0.0, non_negative);
    if (auto x = table.required_number("friction_angle", angle_below_90, "the internal friction angle in degrees"))
      m.friction_angle = *x;
    m.basal_friction_angle = table.number("basal_friction_angle", angle_below_90);
    m.basal_cohesion = table.number("basal_cohesion", non_negative);
    if (const auto layer = table.string("basal_layer")) {
      if (*layer == "element" || *layer == "plane")
        m.basal_layer = *layer;
      else
        table.wrong(*table.find("basal_layer"), "basal_layer",
                    fmt::format("unknown basal layer \"{}\"; known: element, plane", *layer));
    }
    m.pore_fluid = table.string("pore_fluid");  // a material's name: checked once all are read
  } else {
    // Checked so that a wrong value is reported even on the wrong model.
    table.number("yield_stress", non_negative);
    table.number("cohesion", non_negative);
    table.number("friction_angle", angle_below_90);
    table.number("basal_friction_angle", angle_below_90);
    table.number("basal_cohesion", non_negative);
  }
  table.reject_unknown_keys();
  config.materials[name] = std::move(m);
}

void read_materials(Table& top, CaseConfig& config) {
  auto table = top.table("materials");
  if (!table) {
    if (!top.has("materials"))
      top.problems().add(0, "materials", "missing (required): at least one [materials.NAME] section");
    return;
  }
  for (const auto& name : table->keys())
    if (auto material = table->table(name)) read_material(*material, name, config);
  if (table->keys().empty()) top.problems().add(table->line(), "materials", "must define at least one [materials.NAME]");
  // pore_fluid names another material, a Newtonian fluid (the water in a permeable slide's pores).
  std::vector<std::string> names;
  for (const auto& [name, m] : config.materials) names.push_back(name);
  for (const auto& [name, m] : config.materials) {
    if (!m.pore_fluid) continue;
    auto material = table->table(name);
    const toml::value* v = material ? material->find("pore_fluid") : nullptr;
    if (!v) continue;
    const auto fluid = config.materials.find(*m.pore_fluid);
    std::string problem;
    if (fluid == config.materials.end()) {
      const std::string suggestion = closest_match(*m.pore_fluid, names);
      problem = fmt::format("unknown material \"{}\"{}", *m.pore_fluid,
                            suggestion.empty() ? fmt::format("; defined: {}", fmt::join(names, ", "))
                                               : fmt::format("; did you mean \"{}\"?", suggestion));
    } else if (*m.pore_fluid == name) {
      problem = "must name another material (the fluid in this material's pores), not this one";
    } else if (fluid->second.model != MaterialModel::newtonian) {
      problem = fmt::format("must name a newtonian material (\"{}\" is \"{}\")", *m.pore_fluid, to_string(fluid->second.model));
    }
    if (!problem.empty()) material->wrong(*v, "pore_fluid", problem);
  }
}

void read_parts(Table& top, CaseConfig& config, int dimension) {
  auto table = top.table("parts");
  if (!table) {
    if (!top.has("parts"))
      top.problems().add(0, "parts", "missing (required): [parts.GROUP] material = \"NAME\" for each physical group");
    return;
  }
  std::vector<std::string> material_names;
  for (const auto& [name, m] : config.materials) material_names.push_back(name);
  const std::vector<std::size_t> velocity_sizes = dimension == 2 ? std::vector<std::size_t>{2, 3} : std::vector<std::size_t>{3};
  for (const auto& group : table->keys()) {
    auto part = table->table(group);
    if (!part) continue;
    PartSection p;
    p.group = group;
    if (auto material = part->required_string("material", "the name of a [materials.NAME] section")) {
      p.material = *material;
      // Materials with errors are still in config.materials: only truly absent names fail here.
      if (!config.materials.count(*material)) {
        const std::string suggestion = closest_match(*material, material_names);
        part->wrong(*part->find("material"), "material",
                    fmt::format("unknown material \"{}\"{}", *material,
                                suggestion.empty() ? fmt::format("; defined: {}", fmt::join(material_names, ", "))
                                                   : fmt::format("; did you mean \"{}\"?", suggestion)));
      }
    }
    if (auto v = part->numbers("initial_velocity", velocity_sizes))
      p.initial_velocity = {(*v)[0], (*v)[1], v->size() > 2 ? (*v)[2] : 0.0};
    part->reject_unknown_keys();
    config.parts.push_back(std::move(p));
  }
  if (table->keys().empty()) top.problems().add(table->line(), "parts", "must assign a material to at least one physical group");
}

// A [solver] key naming a linear solver: one of linear_solver_names(), else a problem.
std::string linear_solver_name(Table& table, const std::string& key, const std::string& fallback) {
  const auto text = table.string(key);
  if (!text) return fallback;
  const auto& names = linear_solver_names();
  if (std::find(names.begin(), names.end(), *text) != names.end()) return *text;
  const std::string suggestion = closest_match(*text, names);
  table.wrong(*table.find(key), key,
              fmt::format("unknown linear solver \"{}\"{}; known: {}", *text,
                          suggestion.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", suggestion),
                          fmt::join(names, ", ")));
  return fallback;
}

void read_solver(Table& top, CaseConfig& config, int dimension) {
  auto table = top.table("solver");
  SolverSection& s = config.solver;
  if (dimension == 2) s.gravity = {0.0, -9.81, 0.0};
  if (!table) {
    if (!top.has("solver")) top.problems().add(0, "solver", "missing (required): [solver] end_time = simulated time in s");
    return;
  }
  if (auto x = table->required_number("end_time", positive, "the simulated time in s")) s.end_time = *x;
  s.dt = table->number("dt", s.dt, positive);
  s.dt_min = table->number("dt_min", s.dt_min, positive);
  if (s.dt_min > s.dt) table->wrong(*table->find(table->has("dt_min") ? "dt_min" : "dt"), table->has("dt_min") ? "dt_min" : "dt",
                                    fmt::format("dt_min ({}) must not exceed dt ({})", s.dt_min, s.dt));
  s.cfl = table->number("cfl", s.cfl, positive);
  s.alpha = table->number("alpha", s.alpha, positive);
  s.wall_contact_distance = table->number("wall_contact_distance", s.wall_contact_distance, non_negative);
  s.wall_touch_distance = table->number("wall_touch_distance", s.wall_touch_distance, non_negative);
  if (const auto reference = table->string("volume_reference")) {
    if (*reference == "previous" || *reference == "initial")
      s.volume_reference = *reference;
    else
      table->wrong(*table->find("volume_reference"), "volume_reference",
                   fmt::format("unknown volume reference \"{}\"; known: previous, initial", *reference));
  }
  if (const auto momentum = table->string("remesh_momentum")) {
    if (*momentum == "off" || *momentum == "local" || *momentum == "slides")
      s.remesh_momentum = *momentum;
    else
      table->wrong(*table->find("remesh_momentum"), "remesh_momentum",
                   fmt::format("unknown remesh momentum \"{}\"; known: local, slides, off", *momentum));
  }
  s.velocity_tolerance = table->number("velocity_tolerance", s.velocity_tolerance, positive);
  s.pressure_tolerance = table->number("pressure_tolerance", s.pressure_tolerance, positive);
  if (auto x = table->integer("max_iterations", Range{1, HUGE_VAL})) s.max_iterations = *x;
  if (auto x = table->integer("max_cutbacks", non_negative)) s.max_cutbacks = *x;
  if (auto x = table->integer("threads", non_negative)) s.threads = *x;
  if (auto g = table->numbers("gravity", {static_cast<std::size_t>(dimension)}))
    s.gravity = {(*g)[0], (*g)[1], dimension == 3 ? (*g)[2] : 0.0};
  // 3D: K by Jacobi-CG, H by "auto" (CHOLMOD below 10 000 nodes, AMG-CG from there:
  // solver/linalg/linear_solver.hpp, bench/solver/README.md).
  if (dimension == 3) {
    s.momentum_solver = "cg_jacobi";
    s.pressure_solver = "auto";
  }
  s.momentum_solver = linear_solver_name(*table, "momentum_solver", s.momentum_solver);
  s.pressure_solver = linear_solver_name(*table, "pressure_solver", s.pressure_solver);
  table->reject_unknown_keys();
}

void read_output(Table& top, CaseConfig& config) {
  auto table = top.table("output");
  if (!table) return;
  OutputSection& o = config.output;
  o.snapshot_interval = table->number("snapshot_interval", o.snapshot_interval, positive);
  o.raster_resolution = table->number("raster_resolution", o.raster_resolution, non_negative);
  o.wet_threshold = table->number("wet_threshold", o.wet_threshold, positive);
  o.checkpoint_interval = table->number("checkpoint_interval", o.checkpoint_interval, non_negative);
  table->reject_unknown_keys();
}

// [[probes]] and [[sections]]: arrays of tables, each with a unique name.
template <class ReadOne>
void read_named_list(Table& top, const std::string& key, std::string_view kind, ReadOne read_one) {
  const toml::value* list = top.find(key);
  if (!list) return;
  if (!list->is_array() || !std::all_of(list->as_array().begin(), list->as_array().end(),
                                        [](const toml::value& v) { return v.is_table(); })) {
    top.wrong(*list, key, fmt::format("must be an array of tables ([[{}]] blocks) (got {})", key, type_name(*list)));
    return;
  }
  std::map<std::string, int> first_line;
  const auto& array = list->as_array();
  for (std::size_t i = 0; i < array.size(); ++i) {
    Table item(array[i], fmt::format("{}[{}]", key, i), top.problems());
    const auto name = item.required_string("name", fmt::format("a unique name of the {}", kind));
    if (name) {
      if (name->empty()) item.wrong(*item.find("name"), "name", "must not be empty");
      const auto [it, inserted] = first_line.emplace(*name, line_of(*item.find("name")));
      if (!inserted)
        item.wrong(*item.find("name"), "name", fmt::format("duplicate {} name \"{}\" (first defined at line {})", kind, *name, it->second));
    }
    read_one(item, name.value_or(""));
    item.reject_unknown_keys();
  }
}

void read_probes(Table& top, CaseConfig& config) {
  read_named_list(top, "probes", "probe", [&](Table& item, const std::string& name) {
    ProbeSection p;
    p.name = name;
    if (auto x = item.required_number("x", any_number, "x coordinate (CRS units)")) p.x = *x;
    if (auto y = item.required_number("y", any_number, "y coordinate (CRS units)")) p.y = *y;
    p.z = item.number("z");
    config.probes.push_back(std::move(p));
  });
}

void read_sections(Table& top, CaseConfig& config) {
  read_named_list(top, "sections", "section", [&](Table& item, const std::string& name) {
    SectionLine s;
    s.name = name;
    const toml::value* line = item.find("line");
    const bool has_file = item.has("file");
    if (line && has_file) item.wrong(*line, "line", "give either line = [[x, y], ...] or file (+ layer), not both");
    if (!line && !has_file) item.missing("line", "line = [[x1, y1], [x2, y2], ...] or file = \"lines.geojson\"");
    if (line) {
      if (!line->is_array()) {
        item.wrong(*line, "line", fmt::format("must be an array of [x, y] points (got {})", type_name(*line)));
      } else {
        const auto& points = line->as_array();
        bool ok = true;
        for (std::size_t i = 0; i < points.size() && ok; ++i) {
          const auto p = item.to_numbers(points[i], fmt::format("{}[{}]", item.key_path("line"), i), {2});
          if (p) s.line.push_back(to_array2(*p));
          ok = p.has_value();
        }
        if (ok && points.size() < 2)
          item.wrong(*line, "line", fmt::format("a section line needs at least 2 points (got {})", points.size()));
      }
    }
    s.file = item.existing_file("file", config.case_dir);
    s.layer = item.string("layer").value_or("");
    if (item.has("layer") && !has_file) item.wrong(*item.find("layer"), "layer", "applies only together with file");
    s.min_level = item.number("min_level");
    config.sections.push_back(std::move(s));
  });
}

}  // namespace

CaseConfig load_case(const fs::path& case_file) {
  const std::string text = read_text(case_file, case_file);
  toml::value document;
  try {
    std::istringstream stream(text);
    document = toml::parse(stream, case_file.string());
  } catch (const toml::syntax_error& e) {
    throw InputError(syntax_problem(e, case_file));
  } catch (const std::exception& e) {
    throw InputError(Diagnostic{case_file, 0, "", fmt::format("cannot be read as TOML: {}", e.what())});
  }

  CaseConfig config;
  config.case_file = fs::absolute(case_file).lexically_normal();
  config.case_dir = config.case_file.parent_path();
  Problems problems(case_file);
  Table top(document, "", problems);

  read_case(top, config);
  auto terrain = top.table("terrain");
  auto geometry = top.table("geometry");
  if (terrain && geometry)
    problems.add(geometry->line(), "geometry",
                 "a case has [terrain] (real terrain, rasters) or [geometry] (lab case, a .geo file), not both");
  else if (!terrain && !geometry && !top.has("terrain") && !top.has("geometry"))
    problems.add(0, "terrain", "missing (required): [terrain] (real terrain, rasters) or [geometry] (lab case, a .geo file)");
  if (terrain) read_terrain(*terrain, config);
  if (geometry) read_geometry(*geometry, config);
  const int dimension = config.terrain ? 3 : config.geometry ? config.geometry->dimension : 3;

  // Reservoir and dam are located on the DEM; a lab case takes its water from the .geo.
  for (const char* key : {"reservoir", "dam"}) {
    auto table = top.table(key);
    if (!table) continue;
    if (geometry && !terrain) {
      problems.add(table->line(), key, fmt::format("[{}] applies to [terrain] cases only; a lab case takes the water "
                                                   "and walls from the physical groups of its .geo", key));
      continue;
    }
    if (std::string_view(key) == "reservoir") read_reservoir(*table, config);
    else read_dam(*table, config);
  }
  read_mesh(top, config);
  read_materials(top, config);
  read_parts(top, config, dimension);
  read_solver(top, config, dimension);
  read_output(top, config);
  read_probes(top, config);
  read_sections(top, config);
  top.reject_unknown_keys();

  if (!problems.empty()) throw InputError(problems.sorted());
  return config;
}

}  // namespace slidewave::formats
