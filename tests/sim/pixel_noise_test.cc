#include "pixel_noise.h"

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

namespace nbv::sim::internal {
namespace {

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// The pair, filled concurrently, is what Apply(left) then Apply(right) give, bit for bit,
// frame after frame (the seeds are drawn in the same order), and the two images' noise
// differs.
TEST(PixelNoise, PairIsLeftThenRight) {
  cv::Mat left(240, 320, CV_8UC3, cv::Scalar(100, 120, 140));
  cv::Mat right(240, 320, CV_8UC3, cv::Scalar(100, 120, 140));
  cv::randu(left, 0, 256);
  cv::randu(right, 0, 256);
  PixelNoise sequential(2.0, 42), paired(2.0, 42);
  for (int frame = 0; frame < 3; ++frame) {
    const cv::Mat l = sequential.Apply(left);
    const cv::Mat r = sequential.Apply(right);
    const auto [pl, pr] = paired.ApplyToPair(left, right);
    EXPECT_TRUE(Identical(l, pl)) << "frame " << frame;
    EXPECT_TRUE(Identical(r, pr)) << "frame " << frame;
    EXPECT_FALSE(Identical(pl, left)) << "noise was added";
  }
  const cv::Mat flat(240, 320, CV_8UC1, cv::Scalar(128));
  PixelNoise noise(2.0, 7);
  const auto [a, b] = noise.ApplyToPair(flat, flat);
  EXPECT_FALSE(Identical(a, b)) << "left and right draw their own noise";
}

// Sigma 0: the images themselves.
TEST(PixelNoise, ZeroSigmaReturnsTheImages) {
  const cv::Mat image(8, 8, CV_8UC1, cv::Scalar(9));
  PixelNoise noise(0.0, 1);
  const auto [a, b] = noise.ApplyToPair(image, image);
  EXPECT_EQ(a.data, image.data);
  EXPECT_EQ(b.data, image.data);
}

}  // namespace
}  // namespace nbv::sim::internal
