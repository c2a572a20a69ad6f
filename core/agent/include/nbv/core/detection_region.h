#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/model_database.h"
#include "nbv/core/name_value.h"
#include "nbv/core/pose_algebra.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_feature_extractor.h"

namespace nbv {

/// Where the agent lets SIFT look (issue 13, throughput): only where the belief predicts
/// the object, with a full-frame pass often enough that an object the belief has lost (a
/// kidnap) is found again. Config keys under `planner.roi`.
struct DetectionRegionOptions {
  /// false (default): every frame full-frame, the paper's pipeline.
  bool enabled = false;
  /// A full-frame pass every this many frames (and the first frame), >= 1; 1 = always.
  int full_frame_every = 10;
  /// Models at least this probable (and with a pose) make the region, in [0, 1].
  double min_probability = 0.01;
  /// Each bounding-box corner grows by this many standard deviations of its image position
  /// under the pose covariance (first order), >= 0.
  double sigma_multiplier = 3.0;
  /// ... and by this many pixels (SIFT's blobs reach beyond the keypoint; the object moves
  /// between frames), >= 0.
  double margin_px = 16.0;
  /// A region pass whose measurement matched fewer database features than this (the most
  /// for any model) is repeated full-frame on the same frame, >= 0 (0: never).
  int min_matches = 10;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(enabled));
    a->Visit(NBV_NVP(full_frame_every), Bounds{1, 1000000});
    a->Visit(NBV_NVP(min_probability), Bounds{0.0, 1.0});
    a->Visit(NBV_NVP(sigma_multiplier), Bounds{0.0, 100.0});
    a->Visit(NBV_NVP(margin_px), Bounds{0.0, 10000.0});
    a->Visit(NBV_NVP(min_matches), Bounds{0, 1000000});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds Serialize
  /// lists.
  void Validate() const;
};

/// One model's predicted pose: its bounding box in O, the pose estimate X_WO and its
/// covariance in the tangent coordinates of PosePlus (translation, rotation vector in W).
struct PredictedObject {
  Eigen::AlignedBox3d box_O;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();
};

/// The axis-aligned box in O of each model's trained feature points (index = model):
/// where its features can be.
std::vector<Eigen::AlignedBox3d> FeatureBoundingBoxes(const ModelDatabase& database);

/// The region of a stereo pair where `objects` appear when the left camera is at X_WC:
/// in the left image the bounding rectangle of the 8 box corners of every object, each
/// grown by sigma_multiplier standard deviations of its projection (the corner moves by
/// rho + theta x (R p_O) under X (+) (rho, theta)) and by margin_px; in the right image the
/// same rectangle grown to the left by the largest disparity of a grown corner, so that
/// every right partner of a left keypoint at or behind the objects' nearest corner is
/// inside. Clipped to the image. nullopt (detect full-frame) when `objects` is empty, a
/// corner is not in front of the camera, or the region misses the image.
std::optional<StereoRegion> PredictStereoRegion(const std::vector<PredictedObject>& objects,
                                                const Eigen::Isometry3d& X_WC,
                                                const StereoCalibration& calibration,
                                                const DetectionRegionOptions& options);

}  // namespace nbv
