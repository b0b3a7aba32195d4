// FNV-1a, 64 bit: stable hashes for seeds, digests and file names (std::hash is not specified
// across libraries).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stylecost {

constexpr uint64_t kFnvOffset = 1469598103934665603ULL;

// Folds n bytes into h.
inline uint64_t Fnv1a(uint64_t h, const void* data, size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

// The hash of s, started from the offset basis xor seed.
inline uint64_t Fnv1a(uint64_t seed, const std::string& s) {
  return Fnv1a(kFnvOffset ^ seed, s.data(), s.size());
}

}  // namespace stylecost
