// slidewave info: a summary of a file of the pipeline, as indented text or as JSON.
#include <fstream>
#include <functional>
#include <sstream>

#include <fmt/format.h>

#include "cli/app.hpp"
#include "cli/info.hpp"
#include "formats/case_file.hpp"
#include "formats/errors.hpp"

namespace slidewave::cli {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

using Summarizer = std::function<std::optional<FileSummary>(const fs::path&)>;

// Tried in order; the first that recognises the file wins.
const std::vector<Summarizer>& summarizers() {
  static const std::vector<Summarizer> all{summarize_case_file, summarize_json};
  return all;
}

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

ordered_json array2(const std::array<double, 2>& a) { return ordered_json::array({a[0], a[1]}); }

void render(const ordered_json& value, int indent, std::string& out) {
  const std::string pad(2 * indent, ' ');
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string key = value.is_object() ? it.key() : "-";
    if (it->is_structured() && !it->empty() &&
        !(it->is_array() && std::all_of(it->begin(), it->end(), [](const auto& v) { return v.is_primitive(); }))) {
      out += pad + key + (value.is_object() ? ":" : "") + "\n";
      render(*it, indent + 1, out);
    } else {
      out += pad + key + (value.is_object() ? ": " : " ") + (it->is_string() ? it->get<std::string>() : it->dump()) + "\n";
    }
  }
}

}  // namespace

std::optional<FileSummary> summarize_case_file(const fs::path& file) {
  if (lower_extension(file) != ".toml") return std::nullopt;
  const formats::CaseConfig config = formats::load_case(file);
  ordered_json d;
  d["name"] = config.info.name;
  if (!config.info.description.empty()) d["description"] = config.info.description;
  std::vector<std::string> sections{"case"};
  if (config.terrain) sections.push_back("terrain");
  if (config.reservoir) sections.push_back("reservoir");
  if (config.dam) sections.push_back("dam");
  if (config.geometry) sections.push_back("geometry");
  sections.insert(sections.end(), {"materials", "parts", "solver"});
  if (!config.probes.empty()) sections.push_back("probes");
  if (!config.sections.empty()) sections.push_back("sections");
  d["sections"] = sections;
  if (config.terrain) {
    d["terrain"]["dem"] = config.terrain->dem.string();
    if (config.terrain->failure_surface) d["terrain"]["failure_surface"] = config.terrain->failure_surface->string();
    if (config.terrain->slide_thickness) d["terrain"]["slide_thickness"] = config.terrain->slide_thickness->string();
    d["terrain"]["aoi"] = config.terrain->aoi;
  }
  if (config.geometry) {
    d["geometry"]["geo"] = config.geometry->geo.string();
    d["geometry"]["dimension"] = config.geometry->dimension;
  }
  if (config.reservoir) {
    d["reservoir"]["level"] = config.reservoir->level;
    d["reservoir"]["seed"] = array2(config.reservoir->seed);
  }
  if (config.dam) {
    d["dam"]["footprint"] = config.dam->footprint.string();
    d["dam"]["crest"] = config.dam->crest;
  }
  d["materials"] = ordered_json::object();
  for (const auto& [name, m] : config.materials)
    d["materials"][name] = ordered_json{{"model", formats::to_string(m.model)}, {"density", m.density}};
  d["parts"] = ordered_json::object();
  for (const auto& part : config.parts) d["parts"][part.group] = part.material;
  d["end_time"] = config.solver.end_time;
  d["dt"] = config.solver.dt;
  d["probes"] = config.probes.size();
  d["section_lines"] = config.sections.size();
  return FileSummary{"slidewave case file", std::move(d)};
}

std::optional<FileSummary> summarize_json(const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".json" && ext != ".geojson") return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  ordered_json document;
  try {
    document = ordered_json::parse(in);
  } catch (const ordered_json::parse_error& e) {
    throw formats::InputError(formats::Diagnostic{file, 0, "", fmt::format("not valid JSON: {}", e.what())});
  }
  ordered_json d;
  d["type"] = document.type_name();
  if (document.is_object()) {
    ordered_json keys = ordered_json::object();
    for (const auto& [key, value] : document.items())
      keys[key] = value.is_structured() ? fmt::format("{} of {}", value.type_name(), value.size())
                                        : value.dump();
    d["keys"] = std::move(keys);
  } else if (document.is_array()) {
    d["size"] = document.size();
  }
  if (document.is_object() && document.value("type", "") == "FeatureCollection" && document.contains("features"))
    d["features"] = document["features"].size();
  return FileSummary{ext == ".geojson" ? "GeoJSON" : "JSON", std::move(d)};
}

std::string render_text(const fs::path& file, const FileSummary& summary) {
  std::string out = fmt::format("{}: {}\n", file.string(), summary.format);
  render(summary.details, 1, out);
  return out;
}

int cmd_info(const fs::path& file, bool json) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw formats::InputError(formats::Diagnostic{file, 0, "", fs::exists(file, ec) ? "not a regular file" : "no such file"});
  for (const auto& summarize : summarizers()) {
    if (auto summary = summarize(file)) {
      if (json)
        fmt::print("{}\n", ordered_json{{"file", file.string()}, {"format", summary->format}, {"details", summary->details}}.dump(2));
      else
        fmt::print("{}", render_text(file, *summary));
      return exit_code::ok;
    }
  }
  throw formats::InputError(formats::Diagnostic{
      file, 0, "", fmt::format("format not recognised by this version (extension '{}'); known: case file (.toml), JSON (.json, .geojson)",
                               file.extension().string())});
}

}  // namespace slidewave::cli
