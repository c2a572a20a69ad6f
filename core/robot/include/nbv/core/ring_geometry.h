#pragma once

#include <Eigen/Geometry>

namespace nbv {

/// X_BC of the default rig: the camera at `height_m` above the base origin looking along the
/// base's +y axis (towards the ring centre when the base faces the counter-clockwise
/// tangent), optical axes x right, y down, z forward, horizontal.
Eigen::Isometry3d DefaultRingCameraMount(double height_m = 0.15);

/// The base pose B at ring angle `angle_rad` on a ring of radius `radius_m` about W's
/// origin, facing the counter-clockwise tangent (x along the tangent, z up).
Eigen::Isometry3d RingBasePose(double angle_rad, double radius_m);

}  // namespace nbv
