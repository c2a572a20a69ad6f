#pragma once

#include <cstdint>
#include <random>
#include <utility>

#include <opencv2/core.hpp>

namespace nbv::sim::internal {

/// Additive Gaussian pixel noise N(0, sigma^2) on every 8-bit channel, saturated to
/// [0, 255]. Each call draws a fresh cv::RNG seed from a std::mt19937_64 seeded with the
/// trial's seed, so the noise is reproducible for a seed and differs between seeds.
class PixelNoise {
 public:
  PixelNoise(double sigma, std::uint64_t seed);
  /// The noisy copy of `image` (CV_8UC3 or CV_8UC1); the image itself when sigma is 0.
  cv::Mat Apply(const cv::Mat& image);
  /// Apply(left) then Apply(right), the same images bit for bit (the two seeds are drawn in
  /// that order), the two filled concurrently (cv::parallel_for_).
  std::pair<cv::Mat, cv::Mat> ApplyToPair(const cv::Mat& left, const cv::Mat& right);

 private:
  // The noisy copy of `image` from a cv::RNG seeded with `seed`, using `buffer`.
  cv::Mat ApplyWithSeed(const cv::Mat& image, std::uint64_t seed, cv::Mat* buffer) const;

  double sigma_;
  std::mt19937_64 engine_;
  cv::Mat noise_[2];  // reused CV_16S buffers (left, right)
};

}  // namespace nbv::sim::internal
