#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/pose6.h"

namespace nbv {

/// A tangent vector tau = (rho, theta) of a pose: rho a translation (m), theta a rotation
/// vector (rad, axis times angle), both in the world frame W (see PosePlus).
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// A covariance of tangent vectors (m^2, m rad, rad^2 blocks in the order of Vector6d).
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The pose algebra every filter, planner and error report uses: X (+) tau and Y (-) X on
/// rigid poses X_WO (the plus / minus of manif and of Sola et al. 2018, "A micro Lie theory
/// for state estimation in robotics", here the left-hand ones), with Euler angles (Pose6)
/// only at the edges (configs, records, plots).
///
/// The retraction is that of the product SO(3) x R^3, perturbed on the left, in W:
///   X (+) (rho, theta) = (Exp(theta) * R, t + rho),
///   Y (-) X            = (t_Y - t_X, Log(R_Y * R_X^T)).
/// Why the product and not SE(3)'s Exp with its V(theta) coupling: the random walk of Eq. (11)
/// moves an object about its own origin; with SE(3)'s Exp a rotation draw also moves the
/// origin along an arc, so the translation noise would depend on the rotation noise and the
/// mean translation would no longer be the plain weighted mean. Why in W (left) and not in O
/// (right): the per-axis sigmas of the configs and MotionNoiseEstimator are axes of W (z the
/// vertical, smaller sigma; gamma the operator's turn about the vertical), so theta_z is the
/// Euler yaw gamma's increment for every attitude; in O an object on its side would get its
/// "yaw" noise about a horizontal axis. For alpha = beta = 0 and small steps, theta is the
/// increment of (alpha, beta, gamma) to first order.
/// Y (-) X is exact for |theta| < pi: X (+) (Y (-) X) = Y, and X (-) Y = -(Y (-) X).

/// SO(3)'s exponential: the rotation of angle |theta| about theta / |theta| (identity at 0).
Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& theta);
/// SO(3)'s logarithm, the inverse of ExpSo3: a rotation vector of norm in [0, pi]. `R` must be
/// a rotation (orthonormal, det +1).
Eigen::Vector3d LogSo3(const Eigen::Matrix3d& R);

/// X (+) tau (see above).
Eigen::Isometry3d PosePlus(const Eigen::Isometry3d& X, const Vector6d& tau);
/// Y (-) X (see above).
Vector6d PoseMinus(const Eigen::Isometry3d& Y, const Eigen::Isometry3d& X);
/// The same on Euler poses (converted through their isometries; the result's angles are
/// Pose6::FromIsometry's).
Pose6 PosePlus(const Pose6& X, const Vector6d& tau);
Vector6d PoseMinus(const Pose6& Y, const Pose6& X);

/// The weighted Frechet (Karcher) mean of `poses` with `weights` (>= 0, sum > 0): the pose M
/// with sum_i w_i (X_i (-) M) = 0. Translation: the weighted mean; rotation: Gauss-Newton
/// from the pose of largest weight, M <- M (+) (sum_i w_i (X_i (-) M) / sum w), at most
/// `max_iterations` steps, stopping when the step's angle is below 1e-12 rad. Unique while
/// the rotations lie within pi/2 of each other. NBV_DEMAND on empty or mismatched input.
Pose6 PoseMean(const std::vector<Pose6>& poses, const std::vector<double>& weights,
               int max_iterations = 10);
/// The weighted covariance sum_i w_i d_i d_i^T / sum_i w_i of the residuals
/// d_i = X_i (-) mean in tangent coordinates (Vector6d). NBV_DEMAND on mismatched input.
Matrix6d PoseResidualCovariance(const std::vector<Pose6>& poses,
                                const std::vector<double>& weights, const Pose6& mean);

}  // namespace nbv
