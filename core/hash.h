#pragma once
// Small, stable hashes for identities that must be the same on every host and build: fingerprints of a
// planned job list (dataset, experiment, sweeps) and seeded draws keyed by a name.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace uwb::core {

// FNV-1a 64 of `text`, continuing from `h` (the offset basis by default).
inline uint64_t Fnv1a64(std::string_view text, uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

// SplitMix64's finalizer: spreads the bits of a hash before it is used as a uniform draw.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// 16 lowercase hex digits.
inline std::string Hex64(uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

}  // namespace uwb::core
