#include "nbv/core/ring_follower.h"

#include <cmath>

#include <gtest/gtest.h>

namespace nbv {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d OnRing(double angle, double radius, double heading_offset = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle + kPi / 2 + heading_offset, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0);
  return X;
}

// Integrates a differential drive exactly (unicycle, small steps) under the follower.
double Drive(RingFollower& follower, Eigen::Isometry3d& X_WB, double dt, int max_steps) {
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    const WheelCommand c = follower.Step(X_WB);
    if (c.done) break;
    const double v = (c.left_mps + c.right_mps) / 2;
    const double w = (c.right_mps - c.left_mps) / follower.options().axle_length_m;
    const double yaw = std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0));
    X_WB.translation() += v * dt * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
    X_WB.linear() = Eigen::AngleAxisd(yaw + w * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return steps * dt;
}

TEST(RingFollower, OnTheRingFeedForwardGivesTheActionsWheelSpeeds) {
  RingFollowerOptions options;
  RingFollower follower(options);
  const RingAction action = MakeRingAction(0.0, 1.0, 0.2, options.ring_radius_m);
  follower.Start(action);
  const WheelCommand c = follower.Step(OnRing(0.0, 1.0));
  EXPECT_NEAR(c.left_mps, action.LeftWheelSpeed(0.38), 1e-12);
  EXPECT_NEAR(c.right_mps, action.RightWheelSpeed(0.38), 1e-12);
  EXPECT_FALSE(c.done);
}

TEST(RingFollower, ReachesTheTargetAndCorrectsRadialAndHeadingError) {
  RingFollowerOptions options;
  RingFollower follower(options);
  Eigen::Isometry3d X_WB = OnRing(0.3, 1.08, 0.2);  // 8 cm outside, heading off by 0.2 rad
  follower.Start(MakeRingAction(0.3, -1.0, 0.3, 1.0));
  const double t = Drive(follower, X_WB, 0.01, 10000);
  EXPECT_LT(t, 20.0);
  const Eigen::Vector3d target(std::cos(-1.0), std::sin(-1.0), 0);
  EXPECT_LT((X_WB.translation() - target).norm(), 0.02);
  EXPECT_FALSE(follower.active());
}

TEST(RingFollower, NeverExceedsTheWheelSpeedLimit) {
  RingFollowerOptions options;
  RingFollower follower(options);
  follower.Start(MakeRingAction(0.0, 2.0, 0.5, 1.0));
  const WheelCommand c = follower.Step(OnRing(0.0, 1.3, -0.6));
  EXPECT_LE(std::abs(c.left_mps), 0.5 + 1e-12);
  EXPECT_LE(std::abs(c.right_mps), 0.5 + 1e-12);
}

TEST(RingFollower, MakeRingActionTakesTheShorterWay) {
  const RingAction a = MakeRingAction(3.0, -3.0, 0.2, 1.0);  // +0.28 rad across pi
  EXPECT_GT(a.linear_speed_mps, 0);
  EXPECT_NEAR(a.turn_rate_radps, 0.2, 1e-12);
  RingFollower follower(RingFollowerOptions{});
  Eigen::Isometry3d X_WB = OnRing(3.0, 1.0);
  follower.Start(a);
  Drive(follower, X_WB, 0.01, 10000);
  const Eigen::Vector3d target(std::cos(-3.0), std::sin(-3.0), 0);
  EXPECT_LT((X_WB.translation() - target).norm(), 0.02);
  EXPECT_TRUE(MakeRingAction(1.0, 1.0, 0.2, 1.0).linear_speed_mps == 0.0);
}

TEST(RingFollower, RingAngleUnwrapsNearTheGivenAngle) {
  EXPECT_NEAR(RingFollower::RingAngle(OnRing(0.1, 1.0), 2 * kPi), 2 * kPi + 0.1, 1e-12);
  EXPECT_NEAR(RingFollower::RingAngle(OnRing(-3.0, 1.0), 3.0), 2 * kPi - 3.0, 1e-12);
}

TEST(RingFollowerOptions, ValidateNamesTheField) {
  RingFollowerOptions options;
  options.axle_length_m = 0;
  try {
    options.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axle_length_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace nbv
