#include "pixel_noise.h"

#include <opencv2/core/utility.hpp>

namespace nbv::sim::internal {

PixelNoise::PixelNoise(double sigma, std::uint64_t seed) : sigma_(sigma) {
  std::seed_seq seq{static_cast<unsigned>(seed), static_cast<unsigned>(seed >> 32), 3u};
  engine_.seed(seq);
}

cv::Mat PixelNoise::Apply(const cv::Mat& image) {
  if (sigma_ <= 0) return image;
  return ApplyWithSeed(image, engine_(), &noise_[0]);
}

std::pair<cv::Mat, cv::Mat> PixelNoise::ApplyToPair(const cv::Mat& left, const cv::Mat& right) {
  if (sigma_ <= 0) return {left, right};
  const std::uint64_t seeds[2] = {engine_(), engine_()};
  const cv::Mat* in[2] = {&left, &right};
  cv::Mat out[2];
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) out[k] = ApplyWithSeed(*in[k], seeds[k], &noise_[k]);
  });
  return {out[0], out[1]};
}

cv::Mat PixelNoise::ApplyWithSeed(const cv::Mat& image, std::uint64_t seed,
                                  cv::Mat* buffer) const {
  cv::RNG rng(seed);
  buffer->create(image.size(), CV_MAKETYPE(CV_16S, image.channels()));
  rng.fill(*buffer, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma_));
  cv::Mat out;
  cv::add(image, *buffer, out, cv::noArray(), image.type());
  return out;
}

}  // namespace nbv::sim::internal
