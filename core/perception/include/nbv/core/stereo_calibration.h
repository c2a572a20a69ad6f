#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace nbv {

/// Intrinsics of a rectified stereo pair. Both rectified images share the pinhole matrix K;
/// the right camera sits at +baseline_m along the left camera's x axis (optical frame:
/// z forward, x right, y down), so a point at depth Z has disparity d = fx * baseline / Z.
struct StereoCalibration {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< rectified pinhole matrix (px)
  double baseline_m = 0.0;                          ///< distance between optical centres (m)
  cv::Size size;                                    ///< image size (px)

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }

  /// Throws std::invalid_argument naming the bad field, its value and the allowed range
  /// when the calibration is not a plausible camera: an image side outside
  /// [kMinImageSidePx, kMaxImageSidePx], K not a finite pinhole matrix, a focal length
  /// giving a field of view outside [kMinFieldOfViewDeg, kMaxFieldOfViewDeg] on its axis,
  /// the centre outside the image, a baseline outside [kMinBaselineM, kMaxBaselineM].
  void Validate() const;

  static constexpr int kMinImageSidePx = 32;
  static constexpr int kMaxImageSidePx = 16384;
  static constexpr double kMinFieldOfViewDeg = 1.0;
  static constexpr double kMaxFieldOfViewDeg = 170.0;
  static constexpr double kMinBaselineM = 0.005;
  static constexpr double kMaxBaselineM = 5.0;
};

/// Reads a calibration from an OpenCV FileStorage YAML file with keys `image_width`,
/// `image_height`, `camera_matrix` (3x3, rectified) and `baseline` (m). Files written by
/// `nbv calibrate` also carry the raw stereo calibration (M1, D1, M2, D2, R, T, R1, R2,
/// P1, P2, Q); when `camera_matrix` is absent, K is taken from P1 and the baseline from P2.
/// Throws std::runtime_error naming the file and the missing or bad key: a key of the
/// wrong type (an image side that is not an integer, a baseline that is not a number, a
/// matrix that is not an !!opencv-matrix of its size) or a value Validate rejects, and
/// naming the line of a text OpenCV's parser cannot read safely (OpenStereoCalibrationFile).
StereoCalibration LoadStereoCalibration(const std::string& path);

/// Opens a calibration file for reading as LoadStereoCalibration does, for readers of
/// further keys (hw's StereoRectifier reads the raw M1, D1, ...): first checks its text
/// (FindOpenCvYamlTextProblem: OpenCV 4.6's parser hangs on some texts), then opens it
/// and demands a top-level map. Throws std::runtime_error naming the file and the problem.
cv::FileStorage OpenStereoCalibrationFile(const std::string& path);

/// Writes the keys LoadStereoCalibration reads. Throws std::runtime_error naming the file.
void SaveStereoCalibration(const StereoCalibration& calibration, const std::string& path);

}  // namespace nbv
