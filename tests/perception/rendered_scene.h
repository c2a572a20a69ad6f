#pragma once

// Rendered test scenes: one model on the ground plane, rendered off-screen by the
// simulator's StereoRenderer (OSMesa), with the renderer's depth and labels as truth.

#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "nbv/core/stereo_frame.h"
#include "nbv/sim/stereo_renderer.h"
#include "synthetic_stereo.h"

namespace nbv::test {

/// A camera at `distance` from the object's z axis at `azimuth` (in O), `height` above O's
/// origin, looking horizontally at the axis: where the ER-1's head sees the object from.
/// (Built here independently of the training code's LookAt.)
inline Eigen::Isometry3d CameraAround(const Eigen::Isometry3d& X_WO, double azimuth,
                                      double distance, double height = 0.22) {
  const Eigen::Vector3d z(-std::cos(azimuth), -std::sin(azimuth), 0.0);  // towards the axis
  const Eigen::Vector3d y(0.0, 0.0, -1.0);                               // image down
  Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();
  X_OC.linear().col(0) = y.cross(z);
  X_OC.linear().col(1) = y;
  X_OC.linear().col(2) = z;
  X_OC.translation() = Eigen::Vector3d(distance * std::cos(azimuth), distance * std::sin(azimuth), height);
  return X_WO * X_OC;
}

/// X_WO of an object turned by `yaw` about z, standing at `t`.
inline Eigen::Isometry3d Yaw(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = t;
  return X;
}

struct Scene {
  StereoFrame frame;  ///< with Gaussian pixel noise, like the simulator's camera
  cv::Mat depth;      ///< CV_32F left depth (m)
  cv::Mat labels;     ///< CV_8U: 1 object, 4 ground
};

/// The mesh at X_WO on a ground plane, seen from X_WC, with `noise_sigma` grey levels of
/// pixel noise (seeded).
inline Scene Render(const StereoCalibration& calib, const std::string& mesh_path,
                    const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WC,
                    double noise_sigma = 2.0, std::uint64_t seed = 17) {
  sim::StereoRenderer renderer(calib);
  const int ground = renderer.AddGroundPlane(10.0, 0.5, {0.62, 0.60, 0.56}, {0.50, 0.48, 0.45});
  renderer.AddInstance(ground, Eigen::Isometry3d::Identity(), 4);
  renderer.AddInstance(renderer.AddMesh(mesh_path), X_WO, 1);
  const sim::RenderedStereo r = renderer.Render(X_WC);
  Scene s;
  s.frame.left = r.left.clone();
  s.frame.right = r.right.clone();
  if (noise_sigma > 0) AddPixelNoise(s.frame, noise_sigma, seed);
  s.depth = r.depth;
  s.labels = r.labels;
  return s;
}

}  // namespace nbv::test
