#pragma once
// FNV-1a, 64 bits (offset basis 14695981039346656037, prime 1099511628211):
// the one text hash of the project (config_hash, checksums, seeds from names).

#include <cstdint>
#include <string_view>

namespace asaa::core {

constexpr std::uint64_t kFnv1a64Basis = 14695981039346656037ULL;

/// The hash of `bytes`; pass the hash so far as `h` to continue it.
[[nodiscard]] inline std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64Basis) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace asaa::core
