#pragma once

#include <cstdint>

namespace ssg::perception::internal {

// splitmix64: small, fast, and the same sequence on every platform (the standard
// distributions are not), so seeded frames and RANSAC runs are reproducible anywhere.
inline uint64_t NextU64(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
inline double Uniform(uint64_t* s) { return (NextU64(s) >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace ssg::perception::internal
