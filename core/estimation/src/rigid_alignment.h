#pragma once

#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/measurement.h"
#include "nbv/core/measurement_model.h"
#include "nbv/core/model_matcher.h"

namespace nbv::internal {

struct AlignmentResult {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  int num_inliers = 0;
};

/// RANSAC over minimal triples of matches (Eigen::umeyama, no scale), scored by the
/// measurement model's Mahalanobis inlier test, refitted on the inliers. The core's one
/// RANSAC: PoseFilter's initialisation and re-initialisation hypothesis (tested through
/// PoseFilter::InitializeFromMeasurement in pose_filter_test and rendered_perception_test);
/// draws from `rng`. nullopt with fewer than 3 matches.
std::optional<AlignmentResult> RansacAlign(const MeasurementModel& model,
                                           const PreparedMeasurement& prepared,
                                           const Eigen::Isometry3d& X_WC, int iterations,
                                           double inlier_chi2, std::mt19937_64& rng);

}  // namespace nbv::internal
