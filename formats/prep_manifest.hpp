// build/manifest.json: what prep made build/ from, so that run and post can refuse a build/
// that no longer matches the case. A prep key or an input file edited without re-running
// prep would otherwise run (and map) the old mesh without a word: make re-runs prep, a stage
// run by hand does not.
//
//   {"format": 1,
//    "keys":  {"terrain.aoi": [...], "reservoir.level": 700, "mesh.size": 60, ...},
//    "files": {"terrain.dem": {"path": "../data/dem.tif", "fnv1a64": "9c3f..."}, ...}}
//
// Only what prep reads counts: the keys of [terrain], [reservoir], [dam], [geometry] and
// [mesh] that shape the mesh, and the bytes of the files they name. [solver], [output],
// materials, parts, probes and sections do not change build/, so editing them needs no new
// prep. Deterministic (no times; paths relative to the case folder, informative only: a
// moved input with the same bytes is the same input). Prep writes it last, so a build/ with
// a manifest is complete.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/case_config.hpp"
#include "formats/errors.hpp"

namespace slidewave::formats {

// <case_dir>/build/manifest.json.
std::filesystem::path prep_manifest_path(const CaseConfig& config);

// The manifest of the case as it is now (hashes every input file: milliseconds for the
// inputs of the project's cases). Throws InputError naming an input that cannot be read.
nlohmann::ordered_json prep_manifest(const CaseConfig& config);

// Written to a temporary name and renamed when complete.
void write_prep_manifest(const nlohmann::ordered_json& manifest, const std::filesystem::path& path, Overwrite overwrite);

// Every prep key and input file of the case that differs from what build/manifest.json
// records, one diagnostic each, naming the key (and the file) and saying to run prep again;
// empty when build/ is prep's output for the case as it is now. A build/ without a manifest
// (from a prep before the manifest existed) is not refused: a warning says it cannot be
// checked. A manifest that cannot be read is an InputError.
std::vector<Diagnostic> check_prep_manifest(const CaseConfig& config);

// 64-bit FNV-1a of a file's bytes, 16 hexadecimal digits: tells an edited input from the one
// prep read (not a defence against a forged file). Throws InputError when it cannot be read.
std::string content_hash(const std::filesystem::path& file);

}  // namespace slidewave::formats
