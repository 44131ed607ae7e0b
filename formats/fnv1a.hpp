// 64-bit FNV-1a over bytes, in the order they are added. Not a cryptographic hash: it tells
// that bytes changed (a damaged checkpoint, an input edited since prep), not who changed them.
// One implementation for the checkpoint's digest and the prep manifest's file hashes, whose
// values are stored in files and compared across runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace slidewave::formats {

class Fnv1a64 {
 public:
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 1099511628211ull;
    }
  }
  // The text's length, then its bytes (so that "ab" + "c" and "a" + "bc" differ).
  void add_text(const std::string& text) {
    const std::uint64_t size = text.size();
    add(&size, sizeof size);
    add(text.data(), text.size());
  }
  std::string hex() const { return fmt::format("{:016x}", hash_); }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

}  // namespace slidewave::formats
