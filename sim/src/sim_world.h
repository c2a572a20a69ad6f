#pragma once

#include <memory>
#include <random>

#include <Eigen/Geometry>

#include "nbv/core/odometry.h"
#include "nbv/core/ring_follower.h"
#include "nbv/sim/sim_options.h"
#include "operator_policy.h"

namespace nbv::sim::internal {

/// The physical world of a trial, without rendering: a Bullet btDiscreteDynamicsWorld
/// stepped at a fixed step with the ground, the turntable (kinematic, moved by the
/// operator), the object on it (kinematic, rigidly on the turntable) and the ER-1
/// (a dynamic box body whose planar twist is set every step from its two wheel motors,
/// so it collides with the turntable and object like a solid body). Wheel odometry with
/// slip and encoder noise is integrated alongside. Deterministic for a given SimOptions.
class SimWorld {
 public:
  explicit SimWorld(const SimOptions& options);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// One fixed physics step (options.physics_step_s): operator, ring follower (every
  /// control period), wheel motors, Bullet, odometry.
  void Step();
  double time_s() const { return steps_ * options_.physics_step_s; }
  long long steps() const { return steps_; }

  void StartAction(const RingAction& action);
  void StopMotors();
  bool idle() const { return !follower_.active(); }

  Eigen::Isometry3d X_WB() const;  ///< true base pose (planar, z = 0)
  Eigen::Isometry3d X_WT() const;  ///< true turntable top centre
  Eigen::Isometry3d X_WO() const;  ///< true object frame
  Odometry odometry() const;       ///< the robot's own estimate
  const SimOptions& options() const { return options_; }

 private:
  struct Bullet;
  SimOptions options_;
  std::unique_ptr<Bullet> bullet_;
  RingFollower follower_;
  std::unique_ptr<OperatorPolicy> operator_;
  std::mt19937_64 odometry_engine_;
  long long steps_ = 0;
  int steps_per_control_ = 1;
  double command_left_ = 0.0, command_right_ = 0.0;   // follower's wheel commands (m/s)
  double motor_left_ = 0.0, motor_right_ = 0.0;       // motor speeds after accel limit
  double slip_left_ = 0.0, slip_right_ = 0.0;
  double scale_left_ = 0.0, scale_right_ = 0.0;
  double next_slip_change_s_ = 0.0;
  // Odometry state.
  double odo_x_ = 0.0, odo_y_ = 0.0, odo_yaw_ = 0.0;
  double odo_left_m_ = 0.0, odo_right_m_ = 0.0;
  double odo_ring_angle_ = 0.0;
};

}  // namespace nbv::sim::internal
