// Reading case.toml into formats::CaseConfig (formats/case_config.hpp), with validation that
// reports every problem at once. The key reference with units, defaults and ranges is
// docs/case-file.md; keep the two in step.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "formats/case_config.hpp"

namespace slidewave::formats {

// Parses and checks a case file. Paths in it are resolved against its folder and must exist.
// Throws InputError with one Diagnostic (file, line, key, message) per problem found; checks
// of the data inside rasters and vectors (CRS, coverage, DEM range) are left to the stages.
CaseConfig load_case(const std::filesystem::path& case_file);

// The candidate closest to `word` by edit distance, or "" if none is close enough to be
// what was meant (a did-you-mean for misspelt keys).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// Levenshtein distance (insertions, deletions, substitutions; case-sensitive).
std::size_t edit_distance(std::string_view a, std::string_view b);

std::string_view to_string(MaterialModel model);

}  // namespace slidewave::formats
