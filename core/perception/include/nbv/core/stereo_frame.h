#pragma once

#include <opencv2/core.hpp>

namespace nbv {

/// One rectified stereo pair as delivered by a StereoCamera.
/// Images are in OpenCV convention: top row first, 8-bit, BGR (CV_8UC3) or grey (CV_8UC1),
/// both of the calibration's size. Row v of the left image and row v of the right image
/// see the same epipolar line.
struct StereoFrame {
  cv::Mat left;          ///< left rectified image
  cv::Mat right;         ///< right rectified image
  double stamp_s = 0.0;  ///< capture time on the backend's Clock (s)
};

}  // namespace nbv
