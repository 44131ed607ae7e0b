// Errors that cross library boundaries and decide the exit code of the CLI (DESIGN.md):
// InputError -> 3 (invalid case or input data), any other std::exception -> 1.
// Messages name the place: file, line (0 when unknown), key or feature.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace slidewave::formats {

struct Diagnostic {
  std::filesystem::path file;  // the file at fault (case file, raster, mesh, ...)
  int line = 0;                // 1-based line in that file; 0 when it has no lines
  std::string key;             // TOML key (e.g. "materials.slide.density") or place
  std::string message;         // what is wrong, and what would be right

  // "case.toml:12: materials.slide.density: must be > 0 (got -5)"
  std::string to_string() const {
    // Appends rather than `":" + std::string`: GCC 12 warns falsely (-Wrestrict) on the latter.
    std::string s = file.string();
    if (line > 0) s.append(":").append(std::to_string(line));
    if (!key.empty()) s.append(": ").append(key);
    return s.append(": ").append(message);
  }
};

// Invalid case or input data: exit code 3, before any long work starts.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics)
      : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}
  explicit InputError(Diagnostic diagnostic) : InputError(std::vector<Diagnostic>{std::move(diagnostic)}) {}
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  static std::string join(const std::vector<Diagnostic>& diagnostics) {
    std::string s;
    for (const auto& d : diagnostics) {
      if (!s.empty()) s.push_back('\n');
      s.append(d.to_string());
    }
    return s;
  }
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace slidewave::formats
