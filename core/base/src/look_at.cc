#include "nbv/core/look_at.h"

namespace nbv {

Eigen::Isometry3d LookAt(const Eigen::Vector3d& p_W, const Eigen::Vector3d& target_W) {
  const Eigen::Vector3d z = (target_W - p_W).normalized();
  Eigen::Vector3d down(0, 0, -1);
  Eigen::Vector3d x = down.cross(z);
  if (x.norm() < 1e-9) x = Eigen::Vector3d(0, 1, 0).cross(z);  // looking straight up/down
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

}  // namespace nbv
