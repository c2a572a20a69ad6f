#pragma once

#include <Eigen/Geometry>

#include "nbv/core/ring_action.h"

namespace nbv {

/// Geometry and gains of a differential-drive base following a ring about the world origin.
/// Defaults are the ER-1's (Player's constants, shared/reference/hardware.md).
struct RingFollowerOptions {
  double ring_radius_m = 1.0;         ///< R (m), > 0
  double axle_length_m = 0.38;        ///< wheel separation (m), > 0
  double max_wheel_speed_mps = 0.5;   ///< |wheel speed| limit (m/s), > 0
  double angle_tolerance_rad = 0.005; ///< done when |target - angle| is below this (rad)
  double radial_gain = 1.5;           ///< heading correction per metre of radial error (rad/m)
  double heading_gain = 2.0;          ///< yaw-rate correction per radian of heading error (1/s)
  /// Near the target the speed is cut to approach_gain * (distance left along the ring),
  /// but not below min_approach_speed_mps, so the base stops on the target (1/s, m/s).
  double approach_gain = 2.0;
  double min_approach_speed_mps = 0.01;
  double max_heading_correction_rad = 0.5;  ///< bound on the radial heading correction (rad)

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// Wheel speeds for one control step (m/s, + drives forward).
struct WheelCommand {
  double left_mps = 0.0;
  double right_mps = 0.0;
  bool done = false;  ///< the action's target angle was reached; wheels are zero
};

/// The ring-following controller shared by the simulated and the real ER-1 (one code path,
/// so that simulation and hardware execute a RingAction the same way). It drives at the
/// action's speed and turn rate (feed-forward, v / R keeps the base on the ring) and
/// corrects radial and heading error from the base's pose estimate.
class RingFollower {
 public:
  explicit RingFollower(const RingFollowerOptions& options);

  /// Begins `action` (replacing any running one). On the first Step the base's ring angle
  /// is taken on the turn that leaves between -pi/4 and 7pi/4 rad to go in the direction
  /// of travel, so the target may be given wrapped or unwrapped.
  void Start(const RingAction& action);
  /// One control step given the base pose X_WB (from odometry on hardware, from odometry
  /// or truth in simulation). Returns zero wheels and done once the target is reached (or
  /// passed) within angle_tolerance_rad; the action then is no longer active. Wheel speeds
  /// never exceed max_wheel_speed_mps (both are scaled down together, keeping the turn
  /// radius). Without an active action returns zero wheels and done.
  WheelCommand Step(const Eigen::Isometry3d& X_WB);
  /// Abandons the running action.
  void Cancel();
  bool active() const { return active_; }
  const RingFollowerOptions& options() const { return options_; }

  /// Ring angle of a base pose: atan2(y, x) of its origin, unwrapped to lie within pi of
  /// `near_angle_rad`.
  static double RingAngle(const Eigen::Isometry3d& X_WB, double near_angle_rad);

 private:
  RingFollowerOptions options_;
  RingAction action_;
  bool active_ = false;
  bool first_step_ = false;
  double last_angle_rad_ = 0.0;
};

/// The action that takes a base at ring angle `from_rad` to `to_rad` at |speed| m/s along
/// the shorter way round (to_rad is kept unwrapped as given). Speed 0 or from == to gives
/// a "stay" action.
RingAction MakeRingAction(double from_rad, double to_rad, double speed_mps,
                          double ring_radius_m);

}  // namespace nbv
