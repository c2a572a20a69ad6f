#include "rigid_alignment.h"

#include <Eigen/Geometry>

namespace nbv::internal {
namespace {

Eigen::Isometry3d Fit(const Eigen::Matrix3Xd& src_O, const Eigen::Matrix3Xd& dst_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.matrix() = Eigen::umeyama(src_O, dst_W, false);
  return X;
}

}  // namespace

std::optional<AlignmentResult> RansacAlign(const MeasurementModel& model,
                                           const PreparedMeasurement& prepared,
                                           const Eigen::Isometry3d& X_WC, int iterations,
                                           double inlier_chi2, std::mt19937_64& rng) {
  const int n = static_cast<int>(prepared.matched.size());
  if (n < 3) return std::nullopt;
  const auto& points_O = model.model().points_O;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int k = 0; k < n; ++k) {
    src.col(k) = points_O[prepared.matched[k].model_feature];
    dst.col(k) = X_WC * prepared.matched[k].p_C;
  }
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::uniform_int_distribution<int> pick(0, n - 1);
  AlignmentResult best;
  best.num_inliers = -1;
  for (int it = 0; it < iterations; ++it) {
    int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    Eigen::Matrix3d s, d;
    s << src.col(a), src.col(b), src.col(c);
    d << dst.col(a), dst.col(b), dst.col(c);
    // Reject nearly collinear triples: the rotation about their line is undetermined.
    if ((s.col(1) - s.col(0)).cross(s.col(2) - s.col(0)).norm() < 1e-6) continue;
    const Eigen::Isometry3d X_WO = Fit(s, d);
    if (!X_WO.matrix().allFinite()) continue;
    const int inliers = model.CountInliers(prepared, X_CW * X_WO, inlier_chi2);
    if (inliers > best.num_inliers) {
      best.num_inliers = inliers;
      best.X_WO = X_WO;
    }
  }
  if (best.num_inliers < 3) return std::nullopt;
  // Refit on the inliers of the best hypothesis.
  std::vector<int> inl;
  for (int k = 0; k < n; ++k) {
    const auto& t = prepared.matched[k];
    const Eigen::Vector3d r = t.p_C - (X_CW * best.X_WO) * points_O[t.model_feature];
    if (r.dot(t.information * r) < inlier_chi2) inl.push_back(k);
  }
  if (inl.size() >= 3) {
    Eigen::Matrix3Xd s(3, inl.size()), d(3, inl.size());
    for (size_t k = 0; k < inl.size(); ++k) {
      s.col(k) = src.col(inl[k]);
      d.col(k) = dst.col(inl[k]);
    }
    const Eigen::Isometry3d refit = Fit(s, d);
    const int refit_inliers = model.CountInliers(prepared, X_CW * refit, inlier_chi2);
    if (refit.matrix().allFinite() && refit_inliers >= best.num_inliers) {
      best.X_WO = refit;
      best.num_inliers = refit_inliers;
    }
  }
  return best;
}

}  // namespace nbv::internal
