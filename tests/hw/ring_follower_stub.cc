// TEMPORARY test-only stand-in for nbv::RingFollower (core/include/nbv/core/ring_follower.h),
// compiled into the hw tests only while core/src/ring_follower.cc has not landed on main
// (tests/hw/CMakeLists.txt checks). A plain feed-forward + proportional ring follower.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nbv/core/ring_follower.h"

namespace nbv {

void RingFollowerOptions::Validate() const {
  auto positive = [](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "RingFollowerOptions." << field << " = " << v << " must be > 0";
      throw std::invalid_argument(os.str());
    }
  };
  positive("ring_radius_m", ring_radius_m);
  positive("axle_length_m", axle_length_m);
  positive("max_wheel_speed_mps", max_wheel_speed_mps);
  positive("angle_tolerance_rad", angle_tolerance_rad);
}

RingFollower::RingFollower(const RingFollowerOptions& options) : options_(options) {
  options_.Validate();
}

void RingFollower::Start(const RingAction& action) {
  action_ = action;
  active_ = true;
}

void RingFollower::Cancel() { active_ = false; }

double RingFollower::RingAngle(const Eigen::Isometry3d& X_WB, double near_angle_rad) {
  const double a = std::atan2(X_WB.translation().y(), X_WB.translation().x());
  return a + 2 * M_PI * std::round((near_angle_rad - a) / (2 * M_PI));
}

WheelCommand RingFollower::Step(const Eigen::Isometry3d& X_WB) {
  WheelCommand c;
  if (!active_) {
    c.done = true;
    return c;
  }
  const double angle = RingAngle(X_WB, action_.target_angle_rad);
  last_angle_rad_ = angle;
  const double remaining = action_.target_angle_rad - angle;
  const double v = action_.linear_speed_mps;
  if (v == 0.0 || remaining * v <= 0.0 || std::abs(remaining) < options_.angle_tolerance_rad) {
    active_ = false;
    c.done = true;
    return c;
  }
  const Eigen::Vector3d p = X_WB.translation();
  const double radial_error = p.head<2>().norm() - options_.ring_radius_m;
  const double yaw = std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0));
  const double tangent = angle + M_PI / 2;  // the base always faces the CCW tangent
  const double heading_error = std::remainder(tangent - yaw, 2 * M_PI);
  const double desired = heading_error + (v > 0 ? 1 : -1) * options_.radial_gain * radial_error;
  const double w = action_.turn_rate_radps + options_.heading_gain * desired;
  c.left_mps = v - w * options_.axle_length_m / 2;
  c.right_mps = v + w * options_.axle_length_m / 2;
  const double fastest = std::max(std::abs(c.left_mps), std::abs(c.right_mps));
  if (fastest > options_.max_wheel_speed_mps) {
    c.left_mps *= options_.max_wheel_speed_mps / fastest;
    c.right_mps *= options_.max_wheel_speed_mps / fastest;
  }
  return c;
}

RingAction MakeRingAction(double from_rad, double to_rad, double speed_mps, double ring_radius_m) {
  RingAction a;
  a.target_angle_rad = to_rad;
  const double delta = std::remainder(to_rad - from_rad, 2 * M_PI);
  if (speed_mps == 0.0 || delta == 0.0) return a;
  a.linear_speed_mps = (delta > 0 ? 1 : -1) * std::abs(speed_mps);
  a.turn_rate_radps = a.linear_speed_mps / ring_radius_m;
  return a;
}

}  // namespace nbv
