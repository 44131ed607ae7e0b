#include "formats/prep_manifest.hpp"

#include "formats/fnv1a.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>

namespace slidewave::formats {
namespace fs = std::filesystem;

namespace {

constexpr int kFormat = 1;

// The keys prep reads from the case (terrain cases: preproc/terrain_*.cpp; lab cases: the
// .geo file meshed at mesh.size). Per-part sizes as the case gives them: adding one equal to
// mesh.size asks for a new prep that would give the same mesh, a cheap false alarm.
nlohmann::ordered_json prep_keys(const CaseConfig& config) {
  nlohmann::ordered_json keys = nlohmann::ordered_json::object();
  if (config.geometry) {
    keys["geometry.dimension"] = config.geometry->dimension;
    keys["mesh.size"] = config.mesh.size;
    return keys;
  }
  if (config.terrain) keys["terrain.aoi"] = config.terrain->aoi;
  if (config.reservoir) {
    keys["reservoir.level"] = config.reservoir->level;
    keys["reservoir.seed"] = config.reservoir->seed;
  }
  if (config.dam) keys["dam.crest"] = config.dam->crest;
  keys["mesh.size"] = config.mesh.size;
  keys["mesh.growth"] = config.mesh.growth;
  for (const auto& [part, size] : config.mesh.part_size) keys["mesh.part_size." + part] = size;
  return keys;
}

// The input files prep reads, by the key that names them.
std::vector<std::pair<std::string, fs::path>> prep_files(const CaseConfig& config) {
  std::vector<std::pair<std::string, fs::path>> files;
  if (config.geometry) return {{"geometry.geo", config.geometry->geo}};
  if (config.terrain) {
    files.emplace_back("terrain.dem", config.terrain->dem);
    if (config.terrain->failure_surface) files.emplace_back("terrain.failure_surface", *config.terrain->failure_surface);
    if (config.terrain->slide_thickness) files.emplace_back("terrain.slide_thickness", *config.terrain->slide_thickness);
  }
  if (config.dam) files.emplace_back("dam.footprint", config.dam->footprint);
  return files;
}

std::string again(const CaseConfig& config) {
  return "run `slidewave prep " + config.case_file.filename().string() + "` again";
}

std::string value_text(const nlohmann::ordered_json& keys, const std::string& key) {
  return keys.contains(key) ? keys[key].dump() : std::string("unset");
}

// A key whose value differs, or that only one side has.
void compare_keys(const CaseConfig& config, const nlohmann::ordered_json& now, const nlohmann::ordered_json& prep,
                  const fs::path& manifest, std::vector<Diagnostic>& problems) {
  std::vector<std::string> names;
  for (const auto& [key, value] : now.items()) names.push_back(key);
  for (const auto& [key, value] : prep.items())
    if (!now.contains(key)) names.push_back(key);
  for (const auto& key : names) {
    if (now.contains(key) && prep.contains(key) && now[key] == prep[key]) continue;
    problems.push_back({config.case_file, 0, key,
                        fmt::format("is {} but build/ was prepared with {} ({}): {}", value_text(now, key),
                                    value_text(prep, key), manifest.string(), again(config))});
  }
}

// A file whose bytes differ from those prep read (or that prep did not read).
void compare_files(const CaseConfig& config, const nlohmann::ordered_json& now, const nlohmann::ordered_json& prep,
                   const fs::path& manifest, std::vector<Diagnostic>& problems) {
  for (const auto& [key, file] : prep_files(config)) {
    const std::string hash = now[key]["fnv1a64"];
    if (!prep.contains(key)) {
      problems.push_back({file, 0, key, fmt::format("build/ was prepared without it ({}): {}", manifest.string(), again(config))});
    } else if (prep[key].value("fnv1a64", "") != hash) {
      problems.push_back({file, 0, key,
                          fmt::format("changed since prep read it (content hash {}, prep's {} in {}): {}", hash,
                                      prep[key].value("fnv1a64", "?"), manifest.string(), again(config))});
    }
  }
}

}  // namespace

fs::path prep_manifest_path(const CaseConfig& config) { return config.case_dir / "build" / "manifest.json"; }

std::string content_hash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(Diagnostic{file, 0, "", "cannot be read"});
  Fnv1a64 hash;
  std::vector<char> buffer(std::size_t{1} << 20);
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0)
    hash.add(buffer.data(), static_cast<std::size_t>(in.gcount()));
  return hash.hex();
}

nlohmann::ordered_json prep_manifest(const CaseConfig& config) {
  nlohmann::ordered_json manifest;
  manifest["format"] = kFormat;
  manifest["keys"] = prep_keys(config);
  manifest["files"] = nlohmann::ordered_json::object();
  for (const auto& [key, file] : prep_files(config)) {
    if (!fs::is_regular_file(file)) throw InputError(Diagnostic{file, 0, key, "file not found"});
    manifest["files"][key] = {{"path", file.lexically_normal().lexically_relative(config.case_dir.lexically_normal()).generic_string()},
                              {"fnv1a64", content_hash(file)}};
  }
  return manifest;
}

void write_prep_manifest(const nlohmann::ordered_json& manifest, const fs::path& path, Overwrite overwrite) {
  atomic_write_text(path, manifest.dump(2) + "\n", overwrite);
}

std::vector<Diagnostic> check_prep_manifest(const CaseConfig& config) {
  const fs::path path = prep_manifest_path(config);
  if (!fs::exists(path)) {
    spdlog::warn("{} is missing (a build/ of an older prep): cannot check that build/ matches {}; `slidewave prep` writes it",
                 path.string(), config.case_file.filename().string());
    return {};
  }
  nlohmann::ordered_json prep;
  try {
    std::ifstream in(path);
    prep = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(Diagnostic{path, 0, "", std::string("not a prep manifest (") + e.what() + "): " + again(config)});
  }
  if (prep.value("format", 0) != kFormat || !prep.contains("keys") || !prep.contains("files"))
    throw InputError(Diagnostic{path, 0, "format", "not a prep manifest of this version: " + again(config)});
  std::vector<Diagnostic> problems;
  const auto now = prep_manifest(config);
  compare_keys(config, now["keys"], prep["keys"], path, problems);
  compare_files(config, now["files"], prep["files"], path, problems);
  return problems;
}

}  // namespace slidewave::formats
