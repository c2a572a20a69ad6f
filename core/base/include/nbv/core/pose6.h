#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nbv {

/// The paper's object state X = (x, y, z, alpha, beta, gamma) (Sec. III-B, Eq. 1): a
/// translation (m) and Z-Y-X Euler angles (rad) with R = Rz(gamma) * Ry(beta) * Rx(alpha).
/// In the filters it is the object frame O in the world frame W (X_WO). Only the configs,
/// records and plots use the angles; differences, perturbations and means of poses go
/// through the pose algebra (pose_algebra.h).
struct Pose6 {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double z = 0.0;      ///< m
  double alpha = 0.0;  ///< roll about x (rad)
  double beta = 0.0;   ///< pitch about y (rad)
  double gamma = 0.0;  ///< yaw about z (rad)

  /// (x, y, z, alpha, beta, gamma) as a vector.
  Eigen::Matrix<double, 6, 1> ToVector() const;
  static Pose6 FromVector(const Eigen::Matrix<double, 6, 1>& v);

  /// The rigid transform with rotation Rz(gamma) * Ry(beta) * Rx(alpha).
  Eigen::Isometry3d ToIsometry() const;
  /// The inverse of ToIsometry; angles come back wrapped, alpha and gamma in (-pi, pi],
  /// beta in [-pi/2, pi/2]. At beta = +-pi/2 (gimbal lock) alpha is set to 0.
  static Pose6 FromIsometry(const Eigen::Isometry3d& X);

  std::string ToString() const;
};

/// Angle wrapped into (-pi, pi].
double WrapAngle(double angle_rad);
/// Shortest signed difference a - b, wrapped into (-pi, pi].
double AngleDifference(double a_rad, double b_rad);

/// Rz(gamma) * Ry(beta) * Rx(alpha).
Eigen::Matrix3d EulerZyxToRotation(double alpha, double beta, double gamma);

}  // namespace nbv
