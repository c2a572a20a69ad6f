#include "nbv/core/evidence_weight.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "nbv/core/bounds_check.h"

namespace nbv {

void EvidenceWeightOptions::Validate() const {
  ThrowUnlessInBounds(*this, "EvidenceWeightOptions.");
}

double CommonModeExponentFromInformation(const Eigen::Matrix3d& information,
                                         double frame_position_sigma_m) {
  const double trace = information.trace();
  if (!(trace > 0.0) || !std::isfinite(trace)) return 1.0;
  // I_c = (I^-1 + s^2 1)^-1 = I (1 + s^2 I)^-1, which needs no inverse of a possibly
  // singular I (one point, or points on a line).
  const double s2 = frame_position_sigma_m * frame_position_sigma_m;
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + s2 * information;
  const Eigen::Matrix3d I_c = information * A.inverse();
  return std::clamp(I_c.trace() / trace, 0.0, 1.0);
}

Eigen::Matrix3d FrameTranslationInformation(const std::vector<Eigen::Matrix3d>& point_covariances,
                                            double model_point_variance) {
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& c : point_covariances) {
    const Eigen::Matrix3d sigma =
        0.5 * (c + c.transpose()) + model_point_variance * Eigen::Matrix3d::Identity();
    Eigen::LLT<Eigen::Matrix3d> llt(sigma);
    if (llt.info() != Eigen::Success) continue;
    information += llt.solve(Eigen::Matrix3d::Identity());
  }
  return information;
}

double CommonModeExponent(const std::vector<Eigen::Matrix3d>& point_covariances,
                          double model_point_variance, double frame_position_sigma_m) {
  return CommonModeExponentFromInformation(
      FrameTranslationInformation(point_covariances, model_point_variance),
      frame_position_sigma_m);
}

double ViewNovelty(const Eigen::Isometry3d& X_CO, double stamp_s,
                   const std::optional<Eigen::Isometry3d>& previous_X_CO, double previous_stamp_s,
                   const EvidenceWeightOptions& options) {
  if (!previous_X_CO) return 1.0;
  // The camera in the object frame, now and before: what "the same view" means.
  const Eigen::Isometry3d X_OC = X_CO.inverse();
  const Eigen::Isometry3d X_OC_prev = previous_X_CO->inverse();
  const double d_theta =
      Eigen::AngleAxisd(X_OC_prev.linear().transpose() * X_OC.linear()).angle();
  const double range = std::max(1e-3, X_OC.translation().norm());
  const double d_r = (X_OC.translation() - X_OC_prev.translation()).norm() / range;
  const double dt = std::max(0.0, stamp_s - previous_stamp_s);
  const double nu = std::max(std::abs(d_theta), d_r) / options.view_correlation_angle_rad +
                    dt / options.view_correlation_time_s;
  return std::clamp(nu, 0.0, 1.0);
}

}  // namespace nbv
