#include "nbv/core/pose_hypothesis.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "nbv/core/check.h"

namespace nbv {
namespace {

[[noreturn]] void BadOption(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream os;
  os << "PoseRansacOptions." << field << " = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(os.str());
}

double TriangleArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

std::vector<int> CollectInliers(const std::vector<PointCorrespondence>& corr,
                                const std::vector<int>& active, const Eigen::Isometry3d& X_CO,
                                double threshold) {
  std::vector<int> inliers;
  const double t2 = threshold * threshold;
  for (int k : active) {
    if ((X_CO * corr[k].p_O - corr[k].p_C).squaredNorm() < t2) inliers.push_back(k);
  }
  return inliers;
}

}  // namespace

void PoseRansacOptions::Validate() const {
  if (max_iterations < 1) BadOption("max_iterations", max_iterations, "must be >= 1");
  if (!(inlier_threshold_m > 0) || !std::isfinite(inlier_threshold_m))
    BadOption("inlier_threshold_m", inlier_threshold_m, "must be finite and > 0");
  if (min_inliers < 3) BadOption("min_inliers", min_inliers, "must be >= 3");
  if (!(confidence > 0 && confidence < 1)) BadOption("confidence", confidence, "must be in (0, 1)");
  if (!(min_sample_area_m2 >= 0)) BadOption("min_sample_area_m2", min_sample_area_m2, "must be >= 0");
  if (max_hypotheses < 1) BadOption("max_hypotheses", max_hypotheses, "must be >= 1");
  if (refine_iterations < 0) BadOption("refine_iterations", refine_iterations, "must be >= 0");
}

Eigen::Isometry3d FitRigidTransform(const std::vector<PointCorrespondence>& correspondences,
                                    const std::vector<int>& indices) {
  NBV_DEMAND(indices.size() >= 3, "FitRigidTransform needs at least 3 correspondences");
  Eigen::Matrix3Xd src(3, indices.size()), dst(3, indices.size());
  for (size_t k = 0; k < indices.size(); ++k) {
    src.col(k) = correspondences[indices[k]].p_O;
    dst.col(k) = correspondences[indices[k]].p_C;
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/false);
  Eigen::Isometry3d X;
  X.matrix() = T;
  return X;
}

std::vector<PoseHypothesis> EstimatePoseHypotheses(
    const std::vector<PointCorrespondence>& corr, const PoseRansacOptions& options,
    std::mt19937_64& rng) {
  options.Validate();
  std::vector<PoseHypothesis> hypotheses;
  std::vector<int> active(corr.size());
  for (size_t k = 0; k < corr.size(); ++k) active[k] = static_cast<int>(k);
  const double rigid_tolerance = 2.0 * options.inlier_threshold_m;

  while (static_cast<int>(hypotheses.size()) < options.max_hypotheses &&
         static_cast<int>(active.size()) >= options.min_inliers) {
    const int n = static_cast<int>(active.size());
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::vector<int> best_inliers;
    long needed = options.max_iterations;
    for (long it = 0; it < needed && it < options.max_iterations; ++it) {
      const int a = pick(rng);
      int b = pick(rng);
      int c = pick(rng);
      if (a == b || b == c || a == c) continue;
      const PointCorrespondence& A = corr[active[a]];
      const PointCorrespondence& B = corr[active[b]];
      const PointCorrespondence& C = corr[active[c]];
      // A rigid motion keeps distances: reject samples that cannot be one.
      if (std::abs((A.p_O - B.p_O).norm() - (A.p_C - B.p_C).norm()) > rigid_tolerance ||
          std::abs((A.p_O - C.p_O).norm() - (A.p_C - C.p_C).norm()) > rigid_tolerance ||
          std::abs((B.p_O - C.p_O).norm() - (B.p_C - C.p_C).norm()) > rigid_tolerance) {
        continue;
      }
      if (TriangleArea(A.p_O, B.p_O, C.p_O) < options.min_sample_area_m2 ||
          TriangleArea(A.p_C, B.p_C, C.p_C) < options.min_sample_area_m2) {
        continue;
      }
      const Eigen::Isometry3d X = FitRigidTransform(corr, {active[a], active[b], active[c]});
      std::vector<int> inliers = CollectInliers(corr, active, X, options.inlier_threshold_m);
      if (inliers.size() > best_inliers.size()) {
        best_inliers = std::move(inliers);
        const double w = static_cast<double>(best_inliers.size()) / n;
        const double p_good = w * w * w;
        if (p_good >= 1.0) {
          needed = it + 1;
        } else if (p_good > 0.0) {
          const double k = std::log(1.0 - options.confidence) / std::log(1.0 - p_good);
          needed = std::min<long>(options.max_iterations, static_cast<long>(std::ceil(k)));
        }
      }
    }
    if (static_cast<int>(best_inliers.size()) < options.min_inliers) break;

    PoseHypothesis h;
    h.X_CO = FitRigidTransform(corr, best_inliers);
    h.inliers = best_inliers;
    for (int r = 0; r < options.refine_iterations; ++r) {
      std::vector<int> again = CollectInliers(corr, active, h.X_CO, options.inlier_threshold_m);
      if (static_cast<int>(again.size()) < options.min_inliers || again == h.inliers) break;
      h.inliers = std::move(again);
      h.X_CO = FitRigidTransform(corr, h.inliers);
    }
    double sum2 = 0.0;
    for (int k : h.inliers) sum2 += (h.X_CO * corr[k].p_O - corr[k].p_C).squaredNorm();
    h.rms_error_m = std::sqrt(sum2 / h.inliers.size());

    std::vector<int> remaining;
    std::set_difference(active.begin(), active.end(), h.inliers.begin(), h.inliers.end(),
                        std::back_inserter(remaining));
    active = std::move(remaining);
    hypotheses.push_back(std::move(h));
  }
  std::stable_sort(hypotheses.begin(), hypotheses.end(),
                   [](const PoseHypothesis& x, const PoseHypothesis& y) {
                     return x.inliers.size() > y.inliers.size();
                   });
  return hypotheses;
}

std::vector<PointCorrespondence> MakeCorrespondences(const Measurement& measurement,
                                                     const std::vector<FeatureMatch>& matches,
                                                     const ModelEntry& model) {
  std::vector<PointCorrespondence> c;
  c.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    NBV_DEMAND(m.measured >= 0 && m.measured < static_cast<int>(measurement.features.size()),
               "FeatureMatch::measured is outside the measurement");
    NBV_DEMAND(m.model_feature >= 0 && m.model_feature < model.num_features(),
               "FeatureMatch::model_feature is outside the model");
    c.push_back({model.points_O[m.model_feature], measurement.features[m.measured].p_C});
  }
  return c;
}

std::vector<PoseHypothesis> EstimatePoseHypotheses(const Measurement& measurement,
                                                   const std::vector<FeatureMatch>& matches,
                                                   const ModelEntry& model,
                                                   const PoseRansacOptions& options,
                                                   std::mt19937_64& rng) {
  return EstimatePoseHypotheses(MakeCorrespondences(measurement, matches, model), options, rng);
}

}  // namespace nbv
