#include "nbv/core/stereo_calibration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nbv {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("stereo calibration '" + path + "': " + what);
}

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const char* key,
                   int rows, int cols) {
  cv::Mat m;
  fs[key] >> m;
  if (m.empty()) return m;
  if (m.rows != rows || m.cols != cols) {
    std::ostringstream os;
    os << "key '" << key << "' is " << m.rows << "x" << m.cols << ", expected " << rows
       << "x" << cols;
    Fail(path, os.str());
  }
  m.convertTo(m, CV_64F);
  return m;
}

}  // namespace

void StereoCalibration::Validate() const {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream os;
    os << "StereoCalibration." << field << " = " << value << " is invalid: " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (!(fx() > 0) || !std::isfinite(fx())) bad("fx", fx(), "must be > 0");
  if (!(fy() > 0) || !std::isfinite(fy())) bad("fy", fy(), "must be > 0");
  if (!(baseline_m > 0) || !std::isfinite(baseline_m)) bad("baseline_m", baseline_m, "must be > 0");
  if (size.width <= 0) bad("size.width", size.width, "must be > 0");
  if (size.height <= 0) bad("size.height", size.height, "must be > 0");
  if (!(cx() >= 0 && cx() <= size.width)) bad("cx", cx(), "must lie inside the image width");
  if (!(cy() >= 0 && cy() <= size.height)) bad("cy", cy(), "must lie inside the image height");
}

StereoCalibration LoadStereoCalibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) Fail(path, "cannot open file");
  } catch (const cv::Exception& e) {
    Fail(path, std::string("not a readable OpenCV YAML file: ") + e.what());
  }
  StereoCalibration c;
  int width = 0, height = 0;
  if (fs["image_width"].empty() || fs["image_height"].empty()) {
    Fail(path, "missing key 'image_width' or 'image_height'");
  }
  fs["image_width"] >> width;
  fs["image_height"] >> height;
  c.size = cv::Size(width, height);
  cv::Mat K = ReadMatrix(fs, path, "camera_matrix", 3, 3);
  if (!K.empty()) {
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) c.K(r, col) = K.at<double>(r, col);
    if (fs["baseline"].empty()) Fail(path, "key 'camera_matrix' given without 'baseline' (m)");
    fs["baseline"] >> c.baseline_m;
  } else {
    cv::Mat P1 = ReadMatrix(fs, path, "P1", 3, 4);
    cv::Mat P2 = ReadMatrix(fs, path, "P2", 3, 4);
    if (P1.empty() || P2.empty()) {
      Fail(path, "needs either 'camera_matrix' and 'baseline', or rectified 'P1' and 'P2'");
    }
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) c.K(r, col) = P1.at<double>(r, col);
    // OpenCV's stereoRectify: P2(0,3) = -fx * baseline for a horizontal rig.
    c.baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  }
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(path, e.what());
  }
  return c;
}

void SaveStereoCalibration(const StereoCalibration& calibration, const std::string& path) {
  calibration.Validate();
  cv::FileStorage fs;
  if (!fs.open(path, cv::FileStorage::WRITE)) Fail(path, "cannot open file for writing");
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) K.at<double>(r, col) = calibration.K(r, col);
  fs << "image_width" << calibration.size.width;
  fs << "image_height" << calibration.size.height;
  fs << "camera_matrix" << K;
  fs << "baseline" << calibration.baseline_m;
}

}  // namespace nbv
