#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nbv/sim/sim_options.h"

namespace nbv::sim::internal {

/// Planar pose of the turntable: centre (x, y) on the ground in W and yaw about +z.
struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

/// One waypoint of the scripted operator.
struct Waypoint {
  double t_s = 0.0;
  PlanarPose pose;
};

/// Reads `t x y yaw` lines ('#' comments, blank lines allowed). Throws std::runtime_error
/// "FILE:LINE: ..." for a malformed line or times that do not increase, and naming the
/// file when it cannot be read or holds no waypoint.
std::vector<Waypoint> LoadWaypoints(const std::string& path);

/// The operator that moves the object's turntable (paper Sec. IV-A). Step() is called once
/// per physics step with the robot's true position.
class OperatorPolicy {
 public:
  /// `distinguishing_normal_O` is the true model's (zero when it has none: the adversary
  /// then stays still). `yaw_TO` is the object's yaw on the turntable.
  OperatorPolicy(const OperatorOptions& options, const PlanarPose& start,
                 const Eigen::Vector3d& distinguishing_normal_O, double yaw_TO,
                 std::uint64_t seed);

  /// Advances by dt seconds (the time after the step is t_s + dt).
  void Step(double t_s, double dt_s, const Eigen::Vector2d& robot_position_W);
  const PlanarPose& pose() const { return pose_; }

 private:
  // Random walk in position (and yaw when `turn`), kept inside max_offset_m.
  void Walk(double t_s, double dt_s, bool turn);

  OperatorOptions options_;
  PlanarPose pose_;
  Eigen::Vector2d n_T_ = Eigen::Vector2d::Zero();  // distinguishing normal, turntable frame
  std::vector<Waypoint> waypoints_;
  std::mt19937_64 engine_;
  double next_change_s_ = 0.0;
  double vx_ = 0.0, vy_ = 0.0, yaw_rate_ = 0.0;
};

}  // namespace nbv::sim::internal
