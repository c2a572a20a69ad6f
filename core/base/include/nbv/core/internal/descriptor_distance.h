#pragma once

#include <cmath>

namespace nbv::internal {

/// L2 distance between two descriptors of `n` floats, accumulated in float in index order
/// (the one implementation: stereo matching and training's merging both use it, so their
/// thresholds compare the same numbers).
inline float DescriptorDistance(const float* a, const float* b, int n) {
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    const float d = a[k] - b[k];
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace nbv::internal
