#pragma once

#include <Eigen/Geometry>

#include "nbv/core/stereo_camera.h"

namespace nbv {

/// What the training phase (paper Sec. IV-A: "the robot was allowed to learn each object
/// from varying viewpoints") needs from a backend: show one known model at a known pose
/// and look at it from chosen camera poses. The simulator does this exactly; on hardware
/// an operator places the object and the robot drives to the viewpoints.
class TrainingStage {
 public:
  virtual ~TrainingStage() = default;

  /// Presents model `model_index` (index into the ModelSet) with its frame O at X_WO.
  void ShowModel(int model_index, const Eigen::Isometry3d& X_WO) {
    DoShowModel(model_index, X_WO);
  }
  /// Moves the left camera's optical frame towards X_WC; returns the pose it reached
  /// (exact in simulation, from odometry on hardware).
  Eigen::Isometry3d MoveCameraTo(const Eigen::Isometry3d& X_WC) { return DoMoveCameraTo(X_WC); }
  /// The camera that grabs the training views.
  StereoCamera& camera() { return DoCamera(); }

 protected:
  virtual void DoShowModel(int model_index, const Eigen::Isometry3d& X_WO) = 0;
  virtual Eigen::Isometry3d DoMoveCameraTo(const Eigen::Isometry3d& X_WC) = 0;
  virtual StereoCamera& DoCamera() = 0;
};

}  // namespace nbv
