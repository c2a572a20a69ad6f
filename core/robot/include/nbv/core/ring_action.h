#pragma once

#include <string>

namespace nbv {

/// A control action u_k for a robot confined to a ring of radius R about the world origin
/// (paper Sec. IV-A): drive at a constant wheel speed and turn rate that keep the robot on
/// the ring until it reaches target_angle_rad. Angles are the robot's position on the ring,
/// measured in the world frame W about +z from +x (rad). turn_rate_radps = linear_speed_mps
/// / R; a positive linear speed moves counter-clockwise. linear_speed_mps == 0 means "stay".
struct RingAction {
  double target_angle_rad = 0.0;  ///< ring angle to stop at (rad, any real; wrapped by users)
  double linear_speed_mps = 0.0;  ///< forward speed of the base along the ring (m/s, signed)
  double turn_rate_radps = 0.0;   ///< yaw rate of the base (rad/s), v / R on the ring

  /// Wheel speeds of a differential drive executing this action (m/s):
  /// left = v - w * axle / 2, right = v + w * axle / 2.
  double LeftWheelSpeed(double axle_length_m) const {
    return linear_speed_mps - turn_rate_radps * axle_length_m / 2.0;
  }
  double RightWheelSpeed(double axle_length_m) const {
    return linear_speed_mps + turn_rate_radps * axle_length_m / 2.0;
  }

  std::string ToString() const;
};

}  // namespace nbv
