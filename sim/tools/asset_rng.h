#pragma once

#include <cstdint>

#include "nbv/core/internal/splitmix64.h"  // core/base: the project's one splitmix64

namespace nbv::sim::tools {

/// The asset generators' random numbers: a SplitMix64 sequence, the same numbers on every
/// platform and standard library (unlike std::uniform_*_distribution), so that a generator
/// writes the same bytes everywhere.
class AssetRng {
 public:
  explicit AssetRng(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t Next() { return engine_(); }
  int Int(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double Real(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next() >> 11) / 9007199254740992.0;
  }

 private:
  nbv::internal::SplitMix64Engine engine_;
};

}  // namespace nbv::sim::tools
