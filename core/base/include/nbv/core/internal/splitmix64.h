#pragma once

#include <cstdint>

namespace nbv::internal {

/// splitmix64's finaliser: a well-mixed 64-bit value from any seed, for deriving the seeds
/// of independent engines (per decision and candidate, per feature identity).
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace nbv::internal
