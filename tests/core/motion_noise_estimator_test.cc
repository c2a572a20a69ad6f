// The random-walk intensity estimated from tracked motion (MotionNoiseEstimator).
#include "nbv/core/motion_noise_estimator.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace nbv {
namespace {

// An operator turning the object at w rad/s: sigma_gamma = w sqrt(lag), the random walk
// whose one-lag step covers the turn; the other axes stay zero.
TEST(MotionNoiseEstimator, AConstantTurnGivesItsRateTimesTheSquareRootOfTheLag) {
  MotionNoiseEstimatorOptions o;
  o.lag_s = 1.0;
  MotionNoiseEstimator e(o);
  EXPECT_FALSE(e.has_estimate());
  const double w = 0.15;
  for (int k = 0; k <= 100; ++k) {  // 20 s at 5 Hz, wrapping through +-pi
    const double t = 0.2 * k;
    e.Observe(t, Pose6{0.1, 0.0, 0.0, 0.0, 0.0, WrapAngle(3.0 + w * t)});
  }
  ASSERT_TRUE(e.has_estimate());
  const auto sigma = e.SigmaPerSqrtS();
  EXPECT_NEAR(sigma[5], w * std::sqrt(1.0), 1e-6);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(sigma[k], 0.0, 1e-9) << k;
}

// A true random walk of intensity q: the estimate converges to sqrt(q).
TEST(MotionNoiseEstimator, ARandomWalkIsRecovered) {
  MotionNoiseEstimatorOptions o;
  o.lag_s = 1.0;
  o.averaging_time_s = 200.0;
  MotionNoiseEstimator e(o);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sigma_x = 0.02, dt = 0.2;
  Pose6 x;
  for (int k = 0; k < 5000; ++k) {
    x.x += sigma_x * std::sqrt(dt) * n(rng);
    e.Observe(dt * k, x);
  }
  EXPECT_NEAR(e.SigmaPerSqrtS()[0], sigma_x, 0.15 * sigma_x);
}

TEST(MotionNoiseEstimator, ResetForgetsAndBadInputIsAnError) {
  MotionNoiseEstimator e;
  e.Observe(0.0, Pose6{});
  e.Observe(2.0, Pose6{1.0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(e.has_estimate());
  const double sigma = e.SigmaPerSqrtS()[0];
  // Restart: no displacement across the jump, the estimate stays.
  e.Restart();
  e.Observe(2.5, Pose6{5.0, 0, 0, 0, 0, 0});
  EXPECT_EQ(e.SigmaPerSqrtS()[0], sigma);
  e.Reset();
  EXPECT_FALSE(e.has_estimate());
  EXPECT_EQ(e.SigmaPerSqrtS().norm(), 0.0);
  e.Observe(5.0, Pose6{});
  EXPECT_THROW(e.Observe(4.0, Pose6{}), std::invalid_argument);
  EXPECT_THROW(e.Observe(6.0, Pose6{std::nan(""), 0, 0, 0, 0, 0}), std::invalid_argument);
  MotionNoiseEstimatorOptions bad;
  bad.lag_s = 0.0;
  EXPECT_THROW(MotionNoiseEstimator{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace nbv
