#include "nbv/core/ring_geometry.h"

#include <cmath>

namespace nbv {

Eigen::Isometry3d DefaultRingCameraMount(double height_m) {
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  // Columns: camera x (right) = base x, camera y (down) = -base z, camera z (forward) = base y.
  R << 1, 0, 0,
       0, 0, 1,
       0, -1, 0;
  X_BC.linear() = R;
  X_BC.translation() = Eigen::Vector3d(0, 0, height_m);
  return X_BC;
}

Eigen::Isometry3d RingBasePose(double angle_rad, double radius_m) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d R;
  // Columns: x = counter-clockwise tangent, y = towards the centre, z = up.
  R << -s, -c, 0,
        c, -s, 0,
        0, 0, 1;
  X_WB.linear() = R;
  X_WB.translation() = Eigen::Vector3d(radius_m * c, radius_m * s, 0.0);
  return X_WB;
}

}  // namespace nbv
