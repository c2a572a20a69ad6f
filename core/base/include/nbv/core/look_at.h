#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nbv {

/// Camera pose looking from `p_W` at `target_W` with optical z towards the target and
/// image y pointing as close to world -z as possible (an upright camera).
Eigen::Isometry3d LookAt(const Eigen::Vector3d& p_W, const Eigen::Vector3d& target_W);

}  // namespace nbv
