#include "preproc/atomic_output.hpp"

#include <fstream>
#include <stdexcept>

namespace slidewave::preproc {

std::filesystem::path partial_path(const std::filesystem::path& final_path) {
  std::filesystem::path p = final_path;
  const std::string extension = p.extension().string();
  p.replace_extension();
  return p.string() + ".partial" + extension;
}

void write_text_atomically(const std::filesystem::path& final_path, const std::string& text) {
  const auto partial = partial_path(final_path);
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + partial.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + partial.string());
  }
  commit_partial(final_path);
}

void commit_partial(const std::filesystem::path& final_path) {
  std::filesystem::rename(partial_path(final_path), final_path);
}

}  // namespace slidewave::preproc
