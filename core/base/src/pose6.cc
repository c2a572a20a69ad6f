#include "nbv/core/pose6.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nbv {

Eigen::Matrix<double, 6, 1> Pose6::ToVector() const {
  Eigen::Matrix<double, 6, 1> v;
  v << x, y, z, alpha, beta, gamma;
  return v;
}

Pose6 Pose6::FromVector(const Eigen::Matrix<double, 6, 1>& v) {
  return Pose6{v[0], v[1], v[2], v[3], v[4], v[5]};
}

Eigen::Matrix3d EulerZyxToRotation(double alpha, double beta, double gamma) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  const double cg = std::cos(gamma), sg = std::sin(gamma);
  Eigen::Matrix3d R;
  R << cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa,
       sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa,
       -sb, cb * sa, cb * ca;
  return R;
}

Eigen::Isometry3d Pose6::ToIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = EulerZyxToRotation(alpha, beta, gamma);
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Pose6 Pose6::FromIsometry(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  Pose6 p;
  p.x = X.translation().x();
  p.y = X.translation().y();
  p.z = X.translation().z();
  const double sb = std::clamp(-R(2, 0), -1.0, 1.0);
  p.beta = std::asin(sb);
  if (std::abs(sb) > 1.0 - 1e-12) {
    // Gimbal lock: only alpha -/+ gamma is defined; put it all into gamma.
    p.alpha = 0.0;
    p.gamma = std::atan2(-R(0, 1), R(1, 1));
  } else {
    p.alpha = std::atan2(R(2, 1), R(2, 2));
    p.gamma = std::atan2(R(1, 0), R(0, 0));
  }
  p.alpha = WrapAngle(p.alpha);
  p.gamma = WrapAngle(p.gamma);
  return p;
}

std::string Pose6::ToString() const {
  char buf[192];
  std::snprintf(buf, sizeof(buf),
                "Pose6{x=%.4f y=%.4f z=%.4f m, alpha=%.4f beta=%.4f gamma=%.4f rad}", x, y, z,
                alpha, beta, gamma);
  return buf;
}

double WrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  double w = std::remainder(a, 2.0 * M_PI);  // in [-pi, pi]
  if (w <= -M_PI) w += 2.0 * M_PI;
  return w;
}

double AngleDifference(double a, double b) { return WrapAngle(a - b); }

}  // namespace nbv
