#include "nbv/core/pose_algebra.h"

#include <algorithm>

#include "nbv/core/check.h"

namespace nbv {

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
}

Eigen::Vector3d LogSo3(const Eigen::Matrix3d& R) {
  // Through the quaternion: Eigen's AngleAxis takes angle = 2 atan2(|v|, |w|) in [0, pi],
  // accurate at small angles and near pi alike.
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

Eigen::Isometry3d PosePlus(const Eigen::Isometry3d& X, const Vector6d& tau) {
  Eigen::Isometry3d Y = Eigen::Isometry3d::Identity();
  Y.linear() = ExpSo3(tau.tail<3>()) * X.linear();
  Y.translation() = X.translation() + tau.head<3>();
  return Y;
}

Vector6d PoseMinus(const Eigen::Isometry3d& Y, const Eigen::Isometry3d& X) {
  Vector6d tau;
  tau.head<3>() = Y.translation() - X.translation();
  tau.tail<3>() = LogSo3(Y.linear() * X.linear().transpose());
  return tau;
}

Pose6 PosePlus(const Pose6& X, const Vector6d& tau) {
  return Pose6::FromIsometry(PosePlus(X.ToIsometry(), tau));
}

Vector6d PoseMinus(const Pose6& Y, const Pose6& X) {
  return PoseMinus(Y.ToIsometry(), X.ToIsometry());
}

Pose6 PoseMean(const std::vector<Pose6>& poses, const std::vector<double>& weights,
               int max_iterations) {
  NBV_DEMAND(!poses.empty() && poses.size() == weights.size(),
             "PoseMean: needs as many weights as poses, and at least one");
  std::vector<Eigen::Matrix3d> R(poses.size());
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Isometry3d X = poses[i].ToIsometry();
    R[i] = X.linear();
    t += weights[i] * X.translation();
    sum += weights[i];
  }
  NBV_DEMAND(sum > 0.0, "PoseMean: the weights sum to 0");
  const size_t start = std::max_element(weights.begin(), weights.end()) - weights.begin();
  Eigen::Matrix3d mean = R[start];
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < R.size(); ++i) step += weights[i] * LogSo3(R[i] * mean.transpose());
    step /= sum;
    mean = ExpSo3(step) * mean;
    if (step.norm() < 1e-12) break;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = mean;
  X.translation() = t / sum;
  return Pose6::FromIsometry(X);
}

Matrix6d PoseResidualCovariance(const std::vector<Pose6>& poses,
                                const std::vector<double>& weights, const Pose6& mean) {
  NBV_DEMAND(poses.size() == weights.size(),
             "PoseResidualCovariance: poses and weights differ in size");
  const Eigen::Isometry3d M = mean.ToIsometry();
  Matrix6d cov = Matrix6d::Zero();
  double sum = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Vector6d d = PoseMinus(poses[i].ToIsometry(), M);
    cov += weights[i] * d * d.transpose();
    sum += weights[i];
  }
  NBV_DEMAND(sum > 0.0, "PoseResidualCovariance: the weights sum to 0");
  return cov / sum;
}

}  // namespace nbv
