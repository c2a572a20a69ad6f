#pragma once

// Accuracy of sparse stereo matches against a ground-truth disparity map: the fraction of
// matches within 1 px of the true disparity, and how many there are. Shared by
// stereo_accuracy_test.cc and the perception_accuracy benchmark.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_feature_extractor.h"

namespace nbv::test {

/// A rectified grey pair with the true disparity of each left pixel (CV_32F px, NaN where
/// unknown).
struct DisparityTruthPair {
  cv::Mat left, right;
  cv::Mat disparity;
};

/// The Middlebury Cones pair in tests/data/middlebury_cones (see its README).
inline DisparityTruthPair MiddleburyCones() {
  const std::string dir = std::string(NBV_SOURCE_DIR) + "/tests/data/middlebury_cones/";
  DisparityTruthPair p;
  p.left = cv::imread(dir + "left.png", cv::IMREAD_GRAYSCALE);
  p.right = cv::imread(dir + "right.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat x4 = cv::imread(dir + "disparity_left_x4.png", cv::IMREAD_GRAYSCALE);
  if (p.left.empty() || p.right.empty() || x4.empty()) return p;
  x4.convertTo(p.disparity, CV_32F, 0.25);
  p.disparity.setTo(std::numeric_limits<float>::quiet_NaN(), x4 == 0);
  return p;
}

/// The true disparity fx b / Z of a rendered left depth map (CV_32F m; NaN where Z is not
/// positive and finite: the sky).
inline cv::Mat DisparityFromDepth(const cv::Mat& depth, const StereoCalibration& calib) {
  cv::Mat d(depth.size(), CV_32F);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      d.at<float>(v, u) = std::isfinite(z) && z > 0 && z < 1e3f
                              ? static_cast<float>(calib.fx() * calib.baseline_m / z)
                              : std::numeric_limits<float>::quiet_NaN();
    }
  return d;
}

/// How a set of matches compares with the truth. A match is scored where the truth is
/// known and smooth around it (the 3x3 true disparities span <= 1 px, so the truth at a
/// sub-pixel position is well defined): its truth is the bilinear interpolation there.
struct DisparityAccuracy {
  int matches = 0;   ///< all matches
  int scored = 0;    ///< matches with a defined truth
  int within_1px = 0;
  double fraction_within_1px() const { return scored > 0 ? double(within_1px) / scored : 0.0; }
};

/// Scores (u, v, d) triples: u, v the left position, d = u_left - u_right.
inline DisparityAccuracy Score(const std::vector<cv::Point3d>& uvd, const cv::Mat& truth) {
  DisparityAccuracy a;
  for (const cv::Point3d& p : uvd) {
    ++a.matches;
    const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
    if (u < 1 || v < 1 || u >= truth.cols - 1 || v >= truth.rows - 1) continue;
    float lo = 1e30f, hi = -1e30f;
    bool known = true;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const float t = truth.at<float>(v + dv, u + du);
        known = known && std::isfinite(t);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
    if (!known || hi - lo > 1.0f) continue;
    cv::Mat t;
    cv::getRectSubPix(truth, cv::Size(1, 1), cv::Point2f(float(p.x), float(p.y)), t);
    ++a.scored;
    if (std::abs(p.z - t.at<float>(0, 0)) <= 1.0) ++a.within_1px;
  }
  return a;
}

/// The stereo front end's matches as (u, v, d).
inline std::vector<cv::Point3d> StereoPoints(const StereoMatches& m) {
  std::vector<cv::Point3d> out;
  for (const StereoMatch& s : m.matches) out.emplace_back(s.uv.x(), s.uv.y(), s.disparity_px);
  return out;
}

/// Plain OpenCV SIFT with Lowe's ratio test: SIFT on both images, each left descriptor's
/// two nearest right descriptors (brute force L2), kept when best < ratio * second. No
/// epipolar constraint; d = u_left - u_right of the keypoints.
inline std::vector<cv::Point3d> PlainSiftRatioMatches(const cv::Mat& left, const cv::Mat& right,
                                                      double ratio = 0.8) {
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  sift->detectAndCompute(left, cv::noArray(), kl, dl);
  sift->detectAndCompute(right, cv::noArray(), kr, dr);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(dl, dr, knn, 2);
  std::vector<cv::Point3d> out;
  for (const auto& k : knn) {
    if (k.size() < 2 || !(k[0].distance < ratio * k[1].distance)) continue;
    const cv::Point2f a = kl[k[0].queryIdx].pt, b = kr[k[0].trainIdx].pt;
    out.emplace_back(a.x, a.y, a.x - b.x);
  }
  return out;
}

}  // namespace nbv::test
