#include "nbv/hw/stereo_calibrate.h"

#include <glob.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace nbv::hw {
namespace {

bool FindCorners(const cv::Mat& image, const ChessboardSpec& board,
                 std::vector<cv::Point2f>* corners) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  const cv::Size pattern(board.cols, board.rows);
  if (!cv::findChessboardCorners(grey, pattern, *corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return false;
  }
  cv::cornerSubPix(grey, *corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return true;
}

}  // namespace

ChessboardSpec ChessboardSpec::Parse(const std::string& board, double square_m) {
  ChessboardSpec spec;
  char x = 0;
  std::istringstream in(board);
  if (!(in >> spec.cols >> x >> spec.rows) || (x != 'x' && x != 'X') || !in.eof()) {
    throw std::invalid_argument("--board '" + board +
                                "' is not COLSxROWS (inner corners, e.g. 9x6)");
  }
  spec.square_m = square_m;
  spec.Validate();
  return spec;
}

void ChessboardSpec::Validate() const {
  const std::string range = " must be in [2, " + std::to_string(kMaxCornersPerSide) +
                            "] (inner corners per side)";
  if (cols < 2 || cols > kMaxCornersPerSide) {
    throw std::invalid_argument("chessboard cols = " + std::to_string(cols) + range);
  }
  if (rows < 2 || rows > kMaxCornersPerSide) {
    throw std::invalid_argument("chessboard rows = " + std::to_string(rows) + range);
  }
  if (!(square_m > 0 && square_m <= kMaxSquareM)) {
    std::ostringstream os;
    os << "chessboard square = " << square_m << " m must be in (0, " << kMaxSquareM << "] m";
    throw std::invalid_argument(os.str());
  }
}

StereoCalibration StereoCalibrationResult::Rectified() const {
  StereoCalibration c;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = P1.at<double>(r, col);
  c.baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  c.size = image_size;
  return c;
}

StereoCalibrationResult CalibrateStereo(const std::vector<cv::Mat>& left,
                                        const std::vector<cv::Mat>& right,
                                        const ChessboardSpec& board,
                                        const std::vector<std::string>& names) {
  board.Validate();
  if (left.size() != right.size()) {
    throw std::invalid_argument("stereo calibration: " + std::to_string(left.size()) +
                                " left images but " + std::to_string(right.size()) +
                                " right images; they pair up in order");
  }
  auto name = [&](std::size_t i) {
    return i < names.size() ? names[i] : "view " + std::to_string(i);
  };
  StereoCalibrationResult result;
  std::vector<cv::Point3f> board_points;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      board_points.emplace_back(static_cast<float>(c * board.square_m),
                                static_cast<float>(r * board.square_m), 0.0f);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_left, image_right;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (left[i].empty() || right[i].empty()) {
      throw std::invalid_argument("stereo calibration: " + name(i) + " is an empty image");
    }
    if (result.image_size.empty()) result.image_size = left[i].size();
    if (left[i].size() != result.image_size || right[i].size() != result.image_size) {
      auto text = [](const cv::Size& s) {
        return std::to_string(s.width) + "x" + std::to_string(s.height);
      };
      throw std::invalid_argument("stereo calibration: " + name(i) + " is " +
                                  text(left[i].size()) + " (left) and " + text(right[i].size()) +
                                  " (right), the first left view is " + text(result.image_size) +
                                  "; every image must have one size");
    }
    std::vector<cv::Point2f> cl, cr;
    if (!FindCorners(left[i], board, &cl) || !FindCorners(right[i], board, &cr)) {
      result.skipped.push_back(name(i));
      continue;
    }
    object.push_back(board_points);
    image_left.push_back(cl);
    image_right.push_back(cr);
  }
  result.pairs_used = static_cast<int>(object.size());
  if (result.pairs_used < 3) {
    throw std::invalid_argument(
        "stereo calibration: the " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
        " board was found in both images of only " + std::to_string(result.pairs_used) + " of " +
        std::to_string(left.size()) + " views; at least 3 are needed");
  }
  std::vector<cv::Mat> rvecs, tvecs;
  const int mono_flags = cv::CALIB_FIX_K3;
  try {
  cv::calibrateCamera(object, image_left, result.image_size, result.M1, result.D1, rvecs, tvecs,
                      mono_flags);
  cv::calibrateCamera(object, image_right, result.image_size, result.M2, result.D2, rvecs, tvecs,
                      mono_flags);
  result.rms_px = cv::stereoCalibrate(
      object, image_left, image_right, result.M1, result.D1, result.M2, result.D2,
      result.image_size, result.R, result.T, result.E, result.F,
      cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  cv::stereoRectify(result.M1, result.D1, result.M2, result.D2, result.image_size, result.R,
                    result.T, result.R1, result.R2, result.P1, result.P2, result.Q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("stereo calibration: OpenCV could not calibrate from the " +
                             std::to_string(result.pairs_used) + " views with the board found (" +
                             e.err + " in " + e.func + "); check the images and the board size");
  }
  return result;
}

StereoCalibrationResult CalibrateStereoFiles(const std::vector<std::string>& left_paths,
                                             const std::vector<std::string>& right_paths,
                                             const ChessboardSpec& board) {
  auto read = [](const std::string& path) {
    cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    if (img.empty()) throw std::runtime_error("stereo calibration: cannot read image '" + path + "'");
    return img;
  };
  std::vector<cv::Mat> left, right;
  std::vector<std::string> names;
  for (const auto& p : left_paths) left.push_back(read(p));
  for (const auto& p : right_paths) right.push_back(read(p));
  for (std::size_t i = 0; i < left_paths.size(); ++i) {
    names.push_back(left_paths[i] + (i < right_paths.size() ? " + " + right_paths[i] : ""));
  }
  return CalibrateStereo(left, right, board, names);
}

void SaveStereoCalibrationResult(const StereoCalibrationResult& result, const std::string& path) {
  const StereoCalibration rectified = result.Rectified();
  rectified.Validate();
  cv::FileStorage fs;
  if (!fs.open(path, cv::FileStorage::WRITE)) {
    throw std::runtime_error("stereo calibration: cannot write '" + path + "'");
  }
  fs << "image_width" << result.image_size.width;
  fs << "image_height" << result.image_size.height;
  fs << "camera_matrix" << cv::Mat(result.P1(cv::Rect(0, 0, 3, 3)).clone());
  fs << "baseline" << rectified.baseline_m;
  fs << "rms_px" << result.rms_px;
  fs << "pairs_used" << result.pairs_used;
  fs << "M1" << result.M1 << "D1" << result.D1 << "M2" << result.M2 << "D2" << result.D2;
  fs << "R" << result.R << "T" << result.T << "E" << result.E << "F" << result.F;
  fs << "R1" << result.R1 << "R2" << result.R2 << "P1" << result.P1 << "P2" << result.P2;
  fs << "Q" << result.Q;
}

std::vector<std::string> ExpandGlob(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  if (out.empty()) throw std::invalid_argument("no file matches '" + pattern + "'");
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace nbv::hw
