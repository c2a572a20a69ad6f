#pragma once

// Real stereo image pairs with exactly known geometry, made with OpenCV alone: a
// feature-rich texture on a plane, warped into the left and right rectified cameras with the
// plane-induced homography x = K [a_u a_v o] (s, t, 1)^T. The depth of every pixel is the
// ray-plane intersection, so disparity and depth are known independently of the extractor.

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_frame.h"

namespace nbv::test {

/// A grey texture with blobs, bars and rings at many scales and contrasts (deterministic).
inline cv::Mat MakeTexture(int size_px, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  cv::Mat tex(size_px, size_px, CV_8UC1, cv::Scalar(128));
  const int n = size_px * size_px / 180;
  for (int k = 0; k < n; ++k) {
    const cv::Point c(static_cast<int>(unit(rng) * size_px), static_cast<int>(unit(rng) * size_px));
    // Sizes log-uniform between 2 and size/12 texels.
    const double r = 2.0 * std::pow(size_px / 24.0, unit(rng));
    const cv::Scalar grey(static_cast<int>(unit(rng) * 255));
    const double shape = unit(rng);
    if (shape < 0.4) {
      cv::circle(tex, c, static_cast<int>(r), grey, cv::FILLED, cv::LINE_AA);
    } else if (shape < 0.7) {
      const cv::Size axes(static_cast<int>(r), static_cast<int>(r * (0.3 + 0.7 * unit(rng))));
      cv::ellipse(tex, c, axes, unit(rng) * 180.0, 0, 360, grey, cv::FILLED, cv::LINE_AA);
    } else if (shape < 0.9) {
      const cv::Point d(static_cast<int>(r * unit(rng)) + 2, static_cast<int>(r * unit(rng)) + 2);
      cv::rectangle(tex, c - d, c + d, grey, cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(tex, c, static_cast<int>(r), grey, std::max(1, static_cast<int>(r / 4)),
                 cv::LINE_AA);
    }
  }
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.0);
  return tex;
}

/// A textured rectangle in the left camera's optical frame C: texture pixel (s, t)
/// (column, row; pixel centres at integers) sits at p_C = origin_C + s * step_u_C + t * step_v_C.
struct TexturedPlane {
  cv::Mat texture;                                  ///< CV_8UC1
  Eigen::Vector3d origin_C = Eigen::Vector3d::Zero();  ///< texel (0, 0) (m)
  Eigen::Vector3d step_u_C = Eigen::Vector3d::Zero();  ///< one texel along s (m)
  Eigen::Vector3d step_v_C = Eigen::Vector3d::Zero();  ///< one texel along t (m)

  Eigen::Vector3d normal_C() const { return step_u_C.cross(step_v_C).normalized(); }

  /// A square plane of side `side_m`, centred at `centre_C`, turned by `yaw_rad` about the
  /// camera's y axis (0: facing the camera).
  static TexturedPlane Make(const cv::Mat& texture, const Eigen::Vector3d& centre_C, double side_m,
                            double yaw_rad) {
    TexturedPlane p;
    p.texture = texture;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const double step = side_m / texture.cols;
    p.step_u_C = R * Eigen::Vector3d(step, 0, 0);
    p.step_v_C = R * Eigen::Vector3d(0, step, 0);
    p.origin_C = centre_C - p.step_u_C * (texture.cols - 1) / 2.0 - p.step_v_C * (texture.rows - 1) / 2.0;
    return p;
  }
};

/// The homography from texture pixels to the image of a camera displaced by `offset_C`
/// from the left camera (right camera: (baseline, 0, 0)), same orientation.
inline cv::Mat PlaneHomography(const TexturedPlane& plane, const StereoCalibration& calib,
                               const Eigen::Vector3d& offset_C) {
  Eigen::Matrix3d M;
  M.col(0) = plane.step_u_C;
  M.col(1) = plane.step_v_C;
  M.col(2) = plane.origin_C - offset_C;
  const Eigen::Matrix3d H = calib.K * M;
  cv::Mat h(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h.at<double>(r, c) = H(r, c);
  return h;
}

/// Renders the plane into both rectified cameras (grey, background 0). `right_row_shift_px`
/// moves the right image down by that many rows (to break rectification on purpose).
inline StereoFrame RenderPlanePair(const TexturedPlane& plane, const StereoCalibration& calib,
                                   double right_row_shift_px = 0.0) {
  StereoFrame f;
  cv::warpPerspective(plane.texture, f.left, PlaneHomography(plane, calib, Eigen::Vector3d::Zero()),
                      calib.size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat H_right = PlaneHomography(plane, calib, Eigen::Vector3d(calib.baseline_m, 0, 0));
  cv::Mat shift = (cv::Mat_<double>(3, 3) << 1, 0, 0, 0, 1, right_row_shift_px, 0, 0, 1);
  cv::warpPerspective(plane.texture, f.right, shift * H_right, calib.size, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  return f;
}

/// Adds zero-mean Gaussian noise of `sigma` grey levels to both images (seeded).
inline void AddPixelNoise(StereoFrame& frame, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (cv::Mat* image : {&frame.left, &frame.right}) {
    for (int r = 0; r < image->rows; ++r) {
      auto* row = image->ptr<unsigned char>(r);
      for (int c = 0; c < image->cols * image->channels(); ++c) {
        row[c] = cv::saturate_cast<unsigned char>(row[c] + noise(rng));
      }
    }
  }
}

/// The point of the plane seen at left pixel (u, v): ray-plane intersection in C.
inline Eigen::Vector3d PlanePointAt(const TexturedPlane& plane, const StereoCalibration& calib,
                                    double u, double v) {
  const Eigen::Vector3d ray((u - calib.cx()) / calib.fx(), (v - calib.cy()) / calib.fy(), 1.0);
  const Eigen::Vector3d n = plane.normal_C();
  const double t = n.dot(plane.origin_C) / n.dot(ray);
  return t * ray;
}

/// The BumbleBee2 at 320x240 from the repository's calibration asset.
inline StereoCalibration Bumblebee320() {
  return LoadStereoCalibration(std::string(NBV_SOURCE_DIR) +
                               "/assets/calibration/bumblebee2_320x240.yaml");
}

}  // namespace nbv::test
