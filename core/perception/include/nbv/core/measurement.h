#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace nbv {

/// One sparse stereo point of D_k (paper Sec. III-B): a feature found in both rectified
/// images, triangulated in the left camera's optical frame C.
struct StereoFeature {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();      ///< 3-D point in C (m)
  Eigen::Matrix3d cov_C = Eigen::Matrix3d::Identity();  ///< covariance of p_C (m^2)
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();       ///< left-image pixel (px)
  double disparity_px = 0.0;                          ///< u_left - u_right (px)
};

/// The measurement D_k: sparse stereo points, each tagged with a descriptor so that it can
/// be matched to model features (SIFT in the paper). Row i of `descriptors` belongs to
/// features[i]; descriptors are CV_32F (SIFT: 128 columns). Empty when nothing was seen.
struct Measurement {
  double stamp_s = 0.0;                 ///< capture time (s)
  std::vector<StereoFeature> features;  ///< the points
  cv::Mat descriptors;                  ///< features.size() rows, CV_32F
};

}  // namespace nbv
