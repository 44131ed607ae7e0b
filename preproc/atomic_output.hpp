// Every output of prep is written to a temporary name next to its final name and renamed
// only when complete (DESIGN.md): an interrupted prep leaves no half-written file that make
// would take as up to date. Local to preproc until formats/atomic_file.hpp is available.
#pragma once

#include <filesystem>
#include <string>

namespace slidewave::preproc {

// The temporary name keeps the final extension, because gmsh picks the file format from it.
// "build/mesh.msh" -> "build/mesh.partial.msh"
std::filesystem::path partial_path(const std::filesystem::path& final_path);

// Writes `text` to partial_path(final_path), then renames it onto final_path.
void write_text_atomically(const std::filesystem::path& final_path, const std::string& text);

// Renames a completed partial file onto its final name (same folder, so rename is atomic).
void commit_partial(const std::filesystem::path& final_path);

}  // namespace slidewave::preproc
