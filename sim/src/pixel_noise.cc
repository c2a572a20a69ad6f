#include "pixel_noise.h"

namespace nbv::sim::internal {

PixelNoise::PixelNoise(double sigma, std::uint64_t seed) : sigma_(sigma) {
  std::seed_seq seq{static_cast<unsigned>(seed), static_cast<unsigned>(seed >> 32), 3u};
  engine_.seed(seq);
}

cv::Mat PixelNoise::Apply(const cv::Mat& image) {
  if (sigma_ <= 0) return image;
  cv::RNG rng(engine_());
  noise_.create(image.size(), CV_MAKETYPE(CV_16S, image.channels()));
  rng.fill(noise_, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma_));
  cv::Mat out;
  cv::add(image, noise_, out, cv::noArray(), image.type());
  return out;
}

}  // namespace nbv::sim::internal
