#pragma once

#include <Eigen/Geometry>

namespace nbv {

/// What a MobileBase knows about where it is, from its own sensors (wheel encoders):
/// crude, drifting, and all the agent gets on hardware.
struct Odometry {
  double stamp_s = 0.0;            ///< time on the backend's Clock (s)
  double ring_angle_rad = 0.0;     ///< estimated position on the ring (rad, unwrapped)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< planar base pose B in W
  double left_wheel_m = 0.0;       ///< distance travelled by the left wheel (m)
  double right_wheel_m = 0.0;      ///< distance travelled by the right wheel (m)
};

}  // namespace nbv
