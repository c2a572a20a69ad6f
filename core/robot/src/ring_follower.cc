#include "nbv/core/ring_follower.h"

#include "nbv/core/pose6.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace nbv {
namespace {

void RequirePositive(const char* field, double value) {
  if (!(value > 0) || !std::isfinite(value)) {
    std::ostringstream os;
    os << "RingFollowerOptions: " << field << " = " << value << ", must be > 0 and finite";
    throw std::invalid_argument(os.str());
  }
}

void RequireNonNegative(const char* field, double value) {
  if (!(value >= 0) || !std::isfinite(value)) {
    std::ostringstream os;
    os << "RingFollowerOptions: " << field << " = " << value << ", must be >= 0 and finite";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

void RingFollowerOptions::Validate() const {
  RequirePositive("ring_radius_m", ring_radius_m);
  RequirePositive("axle_length_m", axle_length_m);
  RequirePositive("max_wheel_speed_mps", max_wheel_speed_mps);
  RequirePositive("angle_tolerance_rad", angle_tolerance_rad);
  RequireNonNegative("radial_gain", radial_gain);
  RequireNonNegative("heading_gain", heading_gain);
  RequirePositive("approach_gain", approach_gain);
  RequirePositive("min_approach_speed_mps", min_approach_speed_mps);
  RequireNonNegative("max_heading_correction_rad", max_heading_correction_rad);
}

RingFollower::RingFollower(const RingFollowerOptions& options) : options_(options) {
  options_.Validate();
}

void RingFollower::Start(const RingAction& action) {
  action_ = action;
  active_ = action.linear_speed_mps != 0.0;
  first_step_ = true;
}

void RingFollower::Cancel() { active_ = false; }

double RingFollower::RingAngle(const Eigen::Isometry3d& X_WB, double near_angle_rad) {
  const Eigen::Vector3d p = X_WB.translation();
  const double a = std::atan2(p.y(), p.x());
  return near_angle_rad + WrapAngle(a - near_angle_rad);
}

WheelCommand RingFollower::Step(const Eigen::Isometry3d& X_WB) {
  WheelCommand command;
  if (!active_) {
    command.done = true;
    return command;
  }
  const double direction = action_.linear_speed_mps > 0 ? 1.0 : -1.0;
  double angle = 0.0;
  if (first_step_) {
    // Choose the turn of the current angle that leaves between -pi/4 and 7pi/4 to go in
    // the direction of travel: the action's target is reached without a spurious full turn.
    angle = RingAngle(X_WB, action_.target_angle_rad - direction * 0.75 * std::numbers::pi);
    first_step_ = false;
  } else {
    angle = RingAngle(X_WB, last_angle_rad_);
  }
  last_angle_rad_ = angle;
  const double remaining_rad = direction * (action_.target_angle_rad - angle);
  if (remaining_rad <= options_.angle_tolerance_rad) {
    active_ = false;
    command.done = true;
    return command;
  }
  const double R = options_.ring_radius_m;
  // Speed along the ring: the action's, cut near the target.
  const double speed = std::min(std::abs(action_.linear_speed_mps),
                                std::max(options_.min_approach_speed_mps,
                                         options_.approach_gain * remaining_rad * R));
  const double scale = speed / std::abs(action_.linear_speed_mps);
  const double v = direction * speed;
  // Feed-forward turn rate of the action, scaled with the speed (keeps w = v / R).
  double w = action_.turn_rate_radps * scale;
  // Heading correction: the base's x axis should be tangent to the ring (counter-clockwise),
  // tilted inwards when the base is outside the ring (and outwards inside it) in the
  // direction of travel.
  const Eigen::Vector3d p = X_WB.translation();
  const double r = std::hypot(p.x(), p.y());
  const double radial_error = r - R;
  const double correction =
      std::clamp(direction * options_.radial_gain * radial_error,
                 -options_.max_heading_correction_rad, options_.max_heading_correction_rad);
  const double ring_angle = std::atan2(p.y(), p.x());
  const double desired_heading = ring_angle + std::numbers::pi / 2.0 + correction;
  const Eigen::Vector3d x_B = X_WB.linear().col(0);
  const double heading = std::atan2(x_B.y(), x_B.x());
  w += options_.heading_gain * WrapAngle(desired_heading - heading);
  command.left_mps = v - w * options_.axle_length_m / 2.0;
  command.right_mps = v + w * options_.axle_length_m / 2.0;
  const double peak = std::max(std::abs(command.left_mps), std::abs(command.right_mps));
  if (peak > options_.max_wheel_speed_mps) {
    const double k = options_.max_wheel_speed_mps / peak;
    command.left_mps *= k;
    command.right_mps *= k;
  }
  return command;
}

RingAction MakeRingAction(double from_rad, double to_rad, double speed_mps,
                          double ring_radius_m) {
  RingAction action;
  action.target_angle_rad = to_rad;
  if (speed_mps == 0.0 || from_rad == to_rad) return action;
  const double delta = WrapAngle(to_rad - from_rad);
  if (delta == 0.0) return action;
  const double v = (delta > 0 ? 1.0 : -1.0) * std::abs(speed_mps);
  action.linear_speed_mps = v;
  action.turn_rate_radps = v / ring_radius_m;
  return action;
}

}  // namespace nbv
