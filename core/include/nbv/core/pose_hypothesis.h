#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/measurement.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_matcher.h"

namespace nbv {

/// One 3-D to 3-D correspondence: a model feature's point p_O in the object frame O and the
/// measured stereo point p_C it was matched to, in the left camera's optical frame C.
struct PointCorrespondence {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< model point (m, frame O)
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  ///< measured point (m, frame C)
};

/// Options of the RANSAC pose search.
struct PoseRansacOptions {
  int max_iterations = 500;          ///< upper bound on minimal samples drawn, >= 1
  double inlier_threshold_m = 0.015; ///< |X_CO p_O - p_C| below this is an inlier (m), > 0
  int min_inliers = 5;               ///< a hypothesis needs this many inliers, >= 3
  double confidence = 0.999;         ///< adaptive stop once a better one is this unlikely, (0, 1)
  double min_sample_area_m2 = 1e-4;  ///< reject near-collinear samples (triangle area, m^2), >= 0
  int max_hypotheses = 4;            ///< sequential RANSAC: up to this many, >= 1
  int refine_iterations = 3;         ///< re-fit on all inliers, re-collect, this often, >= 0

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// A rigid pose of the object in the camera, with the correspondences that support it.
struct PoseHypothesis {
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();  ///< object O in camera C
  std::vector<int> inliers;   ///< indices into the correspondences, ascending
  double rms_error_m = 0.0;   ///< RMS of |X_CO p_O - p_C| over the inliers (m)
};

/// Least-squares rigid transform (no scale) taking p_O onto p_C for the given indices:
/// Eigen::umeyama. Needs at least 3 non-collinear points (NBV_DEMAND otherwise).
Eigen::Isometry3d FitRigidTransform(const std::vector<PointCorrespondence>& correspondences,
                                    const std::vector<int>& indices);

/// Pose hypotheses X_CO from 3-D/3-D correspondences (paper Sec. IV-A: used to initialise or
/// rescue each model's pose filter): RANSAC with minimal samples of 3 fitted by
/// Eigen::umeyama, the best consensus refined on its inliers; then the inliers are removed
/// and the search repeated (sequential RANSAC), so that an object whose faces look alike
/// (the box set's shared faces) yields one hypothesis per consistent group. Ordered by
/// inlier count, most first; empty when no group reaches min_inliers. Every random draw comes
/// from `rng`, so a given seed gives the same hypotheses. Throws std::invalid_argument for
/// bad options.
std::vector<PoseHypothesis> EstimatePoseHypotheses(
    const std::vector<PointCorrespondence>& correspondences, const PoseRansacOptions& options,
    std::mt19937_64& rng);

/// The correspondences of descriptor matches to one model: (model.points_O[model_feature],
/// measurement.features[measured].p_C) for each match, in match order. NBV_DEMAND on
/// indices out of range (matches come from ModelMatcher on this measurement and model).
std::vector<PointCorrespondence> MakeCorrespondences(const Measurement& measurement,
                                                     const std::vector<FeatureMatch>& matches,
                                                     const ModelEntry& model);

/// Pose hypotheses X_CO of `model` from a measurement and its matches to that model (the
/// Agent's use: initialise or rescue model i's pose filter). Inlier indices refer to
/// `matches`.
std::vector<PoseHypothesis> EstimatePoseHypotheses(const Measurement& measurement,
                                                   const std::vector<FeatureMatch>& matches,
                                                   const ModelEntry& model,
                                                   const PoseRansacOptions& options,
                                                   std::mt19937_64& rng);

}  // namespace nbv
