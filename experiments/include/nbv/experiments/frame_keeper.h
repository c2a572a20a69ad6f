#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "nbv/core/agent_records.h"
#include "nbv/core/measurement.h"
#include "nbv/core/multi_model_tracker.h"

namespace nbv::experiments {

/// What `nbv run --keep-frames` adds to a run directory for the run viewer (`nbv view`):
///   frames/NNNNNN.jpg   the left camera image of frame NNNNNN (JPEG)
///   features.csv        one row per measured feature of every frame: pixel (u, v),
///                       disparity (to 0.001 px), and per model the model feature it matched (-1: none)
///                       and whether the model's pose estimate explains the match
///   frame_details.csv   one row per frame: the camera pose the measurement was taken at
///                       (odometry; and the truth where known), and per model the frame's
///                       log-likelihood, matches and inliers; then the tracker's random
///                       walk after the frame (motion_sigma_<axis>, per sqrt(s), estimated
///                       from the tracked motion), the frame's pose and evidence exponents
///                       (EvidenceWeightOptions), its view novelty and correction steps
/// "Explains" is the estimator's own inlier test (MeasurementModel::CountInliers): the
/// Mahalanobis square of the match's residual at the filter mean after the frame's update
/// below PoseFilterOptions::inlier_chi2. The matches are the ones F1 used (their count per
/// model is frames.csv's matches_<model>). Every row is flushed as it is written.
class FrameKeeper {
 public:
  /// Creates `dir`/frames/ and opens the two files. Keeps a reference to `tracker`, read
  /// after each update. Throws std::runtime_error naming the path it cannot write and
  /// std::invalid_argument for a JPEG quality outside [1, 100].
  FrameKeeper(const std::string& dir, const std::vector<std::string>& model_names,
              const MultiModelTracker& tracker, int jpeg_quality = 85);

  /// Keeps one frame: `record` as the agent logged it, the left image, the measurement
  /// D_k, its matches to every model (matches[i] for model i) and the camera pose X_WC it
  /// was given to the tracker with. Throws std::invalid_argument for a match list count
  /// other than the number of models.
  void Keep(const FrameRecord& record, const cv::Mat& left, const Measurement& measurement,
            const std::vector<std::vector<FeatureMatch>>& matches, const Eigen::Isometry3d& X_WC);

  /// "frames/000012.jpg" for frame 12: the image's path relative to the run directory.
  static std::string ImageName(int frame);

 private:
  std::string dir_;
  std::vector<std::string> model_names_;
  const MultiModelTracker& tracker_;
  int jpeg_quality_;
  std::ofstream features_;
  std::ofstream details_;
};

}  // namespace nbv::experiments
