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
  o.initial_weight_s = 0.0;  // no prior: the observed motion alone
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

// The prior is the estimate until the first displacement over a full lag, then weighs
// initial_weight_s against the observed frames' intervals, both decaying with age: by hand,
// a static object observed every 0.2 s from t = 0 (first displacement at t = 1 s) has, at
// t = 1 + 0.2 n, prior weight w0 f^n and data weight 0.2 (1 + f + ... + f^(n-1)) of zero
// rate, f = exp(-0.2 / T), so sigma = sigma0 sqrt(w0 f^n / (w0 f^n + 0.2 (1 - f^n) / (1 - f))).
TEST(MotionNoiseEstimator, ThePriorHoldsUntilMotionIsObservedAndIsThenForgotten) {
  MotionNoiseEstimatorOptions o;
  o.lag_s = 1.0;
  o.averaging_time_s = 4.0;
  o.initial_weight_s = 2.0;
  MotionNoiseEstimator e(o);
  EXPECT_FALSE(e.has_estimate());
  for (int axis = 0; axis < 6; ++axis) {
    EXPECT_EQ(e.SigmaPerSqrtS()[axis], o.initial_sigma_per_sqrt_s[axis]) << axis;
  }
  const double f = std::exp(-0.2 / o.averaging_time_s);
  for (int k = 0; k <= 100; ++k) {
    e.Observe(0.2 * k, Pose6{0.1, 0.0, 0.0, 0.0, 0.0, 0.3});
    if (k < 5) {
      EXPECT_FALSE(e.has_estimate()) << k;
      EXPECT_EQ(e.SigmaPerSqrtS()[5], o.initial_sigma_per_sqrt_s[5]) << k;
      continue;
    }
    ASSERT_TRUE(e.has_estimate()) << k;
    const int n = k - 5;  // updates after the first
    const double prior = o.initial_weight_s * std::pow(f, n + 1) / f;  // w0 f^n
    const double data = 0.2 * (1.0 - std::pow(f, n + 1)) / (1.0 - f);
    const double expected = o.initial_sigma_per_sqrt_s[5] * std::sqrt(prior / (prior + data));
    EXPECT_NEAR(e.SigmaPerSqrtS()[5], expected, 1e-12 + 1e-9 * expected) << k;
  }
  // After 19 s the prior weighs 2 exp(-19 / 4) / ~4 s of data: under 1% of its variance.
  EXPECT_LT(e.SigmaPerSqrtS()[5], 0.1 * o.initial_sigma_per_sqrt_s[5]);
}

// The estimate's own jitter is not motion: a random walk of sigma_x observed through an
// estimate with independent errors of standard deviation s (reported as its variance)
// gives E[d^2] = sigma_x^2 lag + 2 s^2, and taking the reported variances off recovers
// sigma_x; a static object (sigma_x = 0) then reads ~0, where the raw d^2 reads
// s sqrt(2 / lag). Independent check: the closed form above.
TEST(MotionNoiseEstimator, TheEstimatesReportedVarianceIsNotMistakenForMotion) {
  for (const double sigma_x : {0.0, 0.01}) {
    MotionNoiseEstimatorOptions o;
    o.lag_s = 1.0;
    o.averaging_time_s = 400.0;
    o.initial_weight_s = 0.0;
    MotionNoiseEstimatorOptions raw_options = o;
    raw_options.subtract_estimate_variance = false;
    o.subtract_estimate_variance = true;
    MotionNoiseEstimator e(o), raw(raw_options);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n(0.0, 1.0);
    const double s = 0.006, dt = 0.2;  // raw reads 1.31 sigma_x: outside the 15%
    Vector6d variance = Vector6d::Zero();
    variance[0] = s * s;
    double x = 0.0;
    for (int k = 0; k < 10000; ++k) {
      x += sigma_x * std::sqrt(dt) * n(rng);
      const Pose6 estimate{x + s * n(rng), 0, 0, 0, 0, 0};
      e.Observe(dt * k, estimate, variance);
      raw.Observe(dt * k, estimate, variance);
    }
    const double expected_raw = std::sqrt(sigma_x * sigma_x + 2.0 * s * s / o.lag_s);
    EXPECT_NEAR(raw.SigmaPerSqrtS()[0], expected_raw, 0.1 * expected_raw) << sigma_x;
    if (sigma_x > 0.0) {
      EXPECT_NEAR(e.SigmaPerSqrtS()[0], sigma_x, 0.15 * sigma_x);
    } else {
      EXPECT_LT(e.SigmaPerSqrtS()[0], 0.25 * expected_raw);
    }
  }
  MotionNoiseEstimator e;
  Vector6d negative = Vector6d::Zero();
  negative[3] = -1e-6;
  EXPECT_THROW(e.Observe(0.0, Pose6{}, negative), std::invalid_argument);
}

TEST(MotionNoiseEstimator, ResetForgetsAndBadInputIsAnError) {
  MotionNoiseEstimatorOptions no_prior;
  no_prior.initial_weight_s = 0.0;
  MotionNoiseEstimator e(no_prior);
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
  MotionNoiseEstimator with_prior;  // Reset returns to the prior
  with_prior.Observe(0.0, Pose6{});
  with_prior.Observe(2.0, Pose6{1.0, 0, 0, 0, 0, 0});
  with_prior.Reset();
  EXPECT_EQ(with_prior.SigmaPerSqrtS(), MotionNoiseEstimatorOptions{}.initial_sigma_per_sqrt_s);
  e.Observe(5.0, Pose6{});
  EXPECT_THROW(e.Observe(4.0, Pose6{}), std::invalid_argument);
  EXPECT_THROW(e.Observe(6.0, Pose6{std::nan(""), 0, 0, 0, 0, 0}), std::invalid_argument);
  MotionNoiseEstimatorOptions bad;
  bad.lag_s = 0.0;
  EXPECT_THROW(MotionNoiseEstimator{bad}, std::invalid_argument);
  MotionNoiseEstimatorOptions negative_prior;
  negative_prior.initial_sigma_per_sqrt_s[2] = -0.1;
  EXPECT_THROW(MotionNoiseEstimator{negative_prior}, std::invalid_argument);
}

}  // namespace
}  // namespace nbv
