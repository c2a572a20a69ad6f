#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "nbv/core/stereo_calibration.h"

namespace nbv::hw {

/// A planar chessboard: `cols` x `rows` inner corners, squares `square_m` wide.
struct ChessboardSpec {
  int cols = 9;
  int rows = 6;
  double square_m = 0.025;

  /// Parses "COLSxROWS" (inner corners, e.g. "9x6"); throws std::invalid_argument naming
  /// the text and the expected form.
  static ChessboardSpec Parse(const std::string& board, double square_m);
  /// Throws std::invalid_argument naming the field and value (each side in
  /// [2, kMaxCornersPerSide], square in (0, kMaxSquareM]).
  void Validate() const;
  static constexpr int kMaxCornersPerSide = 100;
  static constexpr double kMaxSquareM = 1.0;
};

/// OpenCV's stereo calibration of a raw pair and the rectification derived from it.
/// Conventions as cv::stereoCalibrate / cv::stereoRectify: p_right = R p_left + T.
struct StereoCalibrationResult {
  cv::Size image_size;
  cv::Mat M1, D1, M2, D2;  ///< raw intrinsics and distortion (k1 k2 p1 p2 k3)
  cv::Mat R, T, E, F;      ///< right camera relative to the left
  cv::Mat R1, R2, P1, P2, Q;  ///< rectification (cv::stereoRectify, zero disparity)
  double rms_px = 0.0;     ///< RMS reprojection error of cv::stereoCalibrate (px)
  int pairs_used = 0;
  std::vector<std::string> skipped;  ///< views where the board was not found in both images

  /// The rectified model core uses: K = P1's 3x3, baseline = -P2(0,3) / P2(0,0).
  StereoCalibration Rectified() const;
};

/// Calibrates from image pairs (same order: left[i] with right[i]); `names` label the
/// views in messages (file names). Throws std::invalid_argument when the counts differ,
/// the sizes differ, or fewer than 3 pairs show the whole board in both images.
StereoCalibrationResult CalibrateStereo(const std::vector<cv::Mat>& left,
                                        const std::vector<cv::Mat>& right,
                                        const ChessboardSpec& board,
                                        const std::vector<std::string>& names = {});

/// Reads the images (std::runtime_error naming an unreadable file) and calibrates.
StereoCalibrationResult CalibrateStereoFiles(const std::vector<std::string>& left_paths,
                                             const std::vector<std::string>& right_paths,
                                             const ChessboardSpec& board);

/// Writes OpenCV FileStorage YAML: image_width, image_height, camera_matrix (rectified),
/// baseline (m), rms_px, M1 D1 M2 D2 R T E F R1 R2 P1 P2 Q — the keys
/// LoadStereoCalibration and StereoRectifier read. Throws std::runtime_error naming the file.
void SaveStereoCalibrationResult(const StereoCalibrationResult& result, const std::string& path);

/// The files matching a shell glob, sorted; throws std::invalid_argument naming the pattern
/// when nothing matches.
std::vector<std::string> ExpandGlob(const std::string& pattern);

}  // namespace nbv::hw
