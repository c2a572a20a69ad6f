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

/// splitmix64 as an engine (Steele, Lea and Flood 2014: the finaliser of a Weyl sequence),
/// a std::uniform_random_bit_generator: the same numbers on every platform and standard
/// library (the asset generators' AssetRng).
class SplitMix64Engine {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64Engine(std::uint64_t seed) : state_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~0ull; }
  result_type operator()() {
    const result_type r = SplitMix64(state_);
    state_ += 0x9e3779b97f4a7c15ull;
    return r;
  }

 private:
  std::uint64_t state_;
};

}  // namespace nbv::internal
