#include "nbv/core/detection_region.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "nbv/core/bounds_check.h"

namespace nbv {

void DetectionRegionOptions::Validate() const {
  ThrowUnlessInBounds(*this, "DetectionRegionOptions.");
}

std::vector<Eigen::AlignedBox3d> FeatureBoundingBoxes(const ModelDatabase& database) {
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const ModelEntry& m : database.models()) {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : m.points_O) box.extend(p);
    boxes.push_back(box);
  }
  return boxes;
}

std::optional<StereoRegion> PredictStereoRegion(const std::vector<PredictedObject>& objects,
                                                const Eigen::Isometry3d& X_WC,
                                                const StereoCalibration& calibration,
                                                const DetectionRegionOptions& options) {
  if (objects.empty()) return std::nullopt;
  constexpr double kMinDepthM = 0.05;
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Matrix3d R_CW = X_CW.linear();
  std::vector<cv::Point3d> points_C;
  std::vector<Eigen::Matrix3d> covariances_C;
  for (const PredictedObject& o : objects) {
    if (o.box_O.isEmpty()) continue;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p_O = o.box_O.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      const Eigen::Vector3d r_W = o.X_WO.linear() * p_O;
      const Eigen::Vector3d p_C = X_CW * (o.X_WO.translation() + r_W);
      if (!(p_C.z() > kMinDepthM)) return std::nullopt;
      // d p_W / d (rho, theta) = [I, -[r_W]x] (PosePlus perturbs on the left, in W).
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>().setIdentity();
      J.rightCols<3>() << 0.0, r_W.z(), -r_W.y(), -r_W.z(), 0.0, r_W.x(), r_W.y(), -r_W.x(), 0.0;
      covariances_C.push_back(R_CW * J * o.covariance * J.transpose() * R_CW.transpose());
      points_C.emplace_back(p_C.x(), p_C.y(), p_C.z());
    }
  }
  if (points_C.empty()) return std::nullopt;
  cv::Matx33d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = calibration.K(r, c);
  std::vector<cv::Point2d> uv;
  cv::Mat jacobian;  // 2N x (3 rvec + 3 tvec + ...): the tvec columns are d(u, v) / d p_C
  cv::projectPoints(points_C, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, cv::noArray(), uv,
                    jacobian);
  double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
  double max_disparity = 0.0;
  for (size_t i = 0; i < uv.size(); ++i) {
    Eigen::Matrix<double, 2, 3> J;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) J(r, c) = jacobian.at<double>(static_cast<int>(2 * i) + r, 3 + c);
    const Eigen::Matrix2d cov_uv = J * covariances_C[i] * J.transpose();
    const double du = options.sigma_multiplier * std::sqrt(std::max(0.0, cov_uv(0, 0))) + options.margin_px;
    const double dv = options.sigma_multiplier * std::sqrt(std::max(0.0, cov_uv(1, 1))) + options.margin_px;
    u_min = std::min(u_min, uv[i].x - du);
    u_max = std::max(u_max, uv[i].x + du);
    v_min = std::min(v_min, uv[i].y - dv);
    v_max = std::max(v_max, uv[i].y + dv);
    // The corner brought nearer by its depth's sigma_multiplier standard deviations.
    const double z = std::max(kMinDepthM, points_C[i].z - options.sigma_multiplier *
                                                              std::sqrt(std::max(0.0, covariances_C[i](2, 2))));
    max_disparity = std::max(max_disparity, calibration.fx() * calibration.baseline_m / z);
  }
  const cv::Rect image(cv::Point(0, 0), calibration.size);
  const auto rect = [&image](double x0, double y0, double x1, double y1) {
    const cv::Point tl(static_cast<int>(std::floor(std::max(x0, -1.0))),
                       static_cast<int>(std::floor(std::max(y0, -1.0))));
    const cv::Point br(static_cast<int>(std::ceil(std::min(x1, image.width + 1.0))),
                       static_cast<int>(std::ceil(std::min(y1, image.height + 1.0))));
    return cv::Rect(tl, br) & image;
  };
  StereoRegion region;
  region.left = rect(u_min, v_min, u_max, v_max);
  if (region.left.empty()) return std::nullopt;
  region.right = rect(u_min - max_disparity - options.margin_px, v_min, u_max, v_max);
  return region;
}

}  // namespace nbv
