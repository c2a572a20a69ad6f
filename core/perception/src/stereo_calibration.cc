#include "nbv/core/stereo_calibration.h"

#include "nbv/core/opencv_yaml_text.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace nbv {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("stereo calibration '" + path + "': " + what);
}

// What a FileNode holds, for messages.
std::string Describe(const cv::FileNode& n) {
  if (n.isString()) return "the text '" + n.string() + "'";
  if (n.isInt()) return "the integer " + std::to_string(static_cast<int>(n));
  if (n.isReal()) {
    std::ostringstream os;
    os << "the number " << static_cast<double>(n);
    return os.str();
  }
  if (n.isSeq()) return "a list";
  if (n.isMap()) return "a map";
  return "nothing";
}

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const char* key,
                   int rows, int cols) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return cv::Mat();
  // OpenCV allocates rows x cols before it reads the data: check them first (a text
  // "cols: (4" was read as 2147483647 and asked for 51 GB).
  if (node.isMap() && !(node["rows"].isInt() && static_cast<int>(node["rows"]) == rows &&
                        node["cols"].isInt() && static_cast<int>(node["cols"]) == cols)) {
    Fail(path, std::string("key '") + key + "' must be a " + std::to_string(rows) + "x" +
                   std::to_string(cols) + " !!opencv-matrix (rows: " + std::to_string(rows) +
                   ", cols: " + std::to_string(cols) + "), got rows " +
                   Describe(node["rows"]) + ", cols " + Describe(node["cols"]));
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    Fail(path, std::string("key '") + key + "' is not a readable !!opencv-matrix (" + e.err + ")");
  }
  if (m.empty()) {
    Fail(path, std::string("key '") + key + "' must be a " + std::to_string(rows) + "x" +
                   std::to_string(cols) + " !!opencv-matrix, got " + Describe(node));
  }
  if (m.rows != rows || m.cols != cols) {
    std::ostringstream os;
    os << "key '" << key << "' is " << m.rows << "x" << m.cols << ", expected " << rows
       << "x" << cols;
    Fail(path, os.str());
  }
  m.convertTo(m, CV_64F);
  return m;
}

int ReadImageSide(const cv::FileStorage& fs, const std::string& path, const char* key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) Fail(path, std::string("missing key '") + key + "'");
  if (!node.isInt()) {
    Fail(path, std::string("key '") + key + "' must be an integer number of pixels, got " +
                   Describe(node));
  }
  return static_cast<int>(node);
}

// The first field of `c` outside its plausible range: {field, "<field> = <value> is
// invalid: <allowed>"}; field is "" when every field is plausible.
std::pair<std::string, std::string> FindProblem(const StereoCalibration& c) {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream os;
    os << "StereoCalibration." << field << " = " << value << " is invalid: " << allowed;
    return std::make_pair(field, os.str());
  };
  using C = StereoCalibration;
  for (const auto& [field, side] : {std::pair<const char*, int>{"size.width", c.size.width},
                                    {"size.height", c.size.height}}) {
    if (side < C::kMinImageSidePx || side > C::kMaxImageSidePx) {
      return bad(field, side, "must be in [" + std::to_string(C::kMinImageSidePx) + ", " +
                                  std::to_string(C::kMaxImageSidePx) + "] px");
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) {
      if (!std::isfinite(c.K(r, col))) {
        return bad("K(" + std::to_string(r) + ", " + std::to_string(col) + ")", c.K(r, col),
                   "every entry of K must be finite");
      }
    }
  }
  if (c.K(1, 0) != 0.0 || c.K(2, 0) != 0.0 || c.K(2, 1) != 0.0 || c.K(2, 2) != 1.0) {
    return bad("K(2, 2)", c.K(2, 2),
               "K must be a pinhole matrix [fx s cx; 0 fy cy; 0 0 1] (K(1,0), K(2,0), K(2,1) "
               "= 0, K(2,2) = 1)");
  }
  // Focal lengths: a field of view of kMinFieldOfViewDeg to kMaxFieldOfViewDeg per axis.
  for (const auto& [field, f, side] :
       {std::tuple<const char*, double, int>{"fx", c.fx(), c.size.width},
        {"fy", c.fy(), c.size.height}}) {
    const double lo = side / (2.0 * std::tan(C::kMaxFieldOfViewDeg * std::numbers::pi / 360.0));
    const double hi = side / (2.0 * std::tan(C::kMinFieldOfViewDeg * std::numbers::pi / 360.0));
    if (!(f >= lo && f <= hi)) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "] px for an image side of " << side
         << " px (a field of view of " << C::kMinFieldOfViewDeg << " to "
         << C::kMaxFieldOfViewDeg << " deg)";
      return bad(field, f, os.str());
    }
  }
  if (!(c.cx() >= 0 && c.cx() <= c.size.width)) {
    return bad("cx", c.cx(), "must lie inside the image width");
  }
  if (!(c.cy() >= 0 && c.cy() <= c.size.height)) {
    return bad("cy", c.cy(), "must lie inside the image height");
  }
  if (!(c.baseline_m >= C::kMinBaselineM && c.baseline_m <= C::kMaxBaselineM)) {
    std::ostringstream os;
    os << "must be in [" << C::kMinBaselineM << ", " << C::kMaxBaselineM << "] m";
    return bad("baseline_m", c.baseline_m, os.str());
  }
  return {"", ""};
}

// The keys of an opened file (LoadStereoCalibration).
StereoCalibration ReadKeys(const cv::FileStorage& fs, const std::string& path);

}  // namespace

void StereoCalibration::Validate() const {
  const auto [field, message] = FindProblem(*this);
  if (!field.empty()) throw std::invalid_argument(message);
}

cv::FileStorage OpenStereoCalibrationFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open file");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // Before OpenCV sees it: some texts keep cv::FileStorage::open busy for ever.
  if (const std::string problem = FindOpenCvYamlTextProblem(text); !problem.empty()) {
    Fail(path, problem);
  }
  cv::FileStorage fs;
  bool opened = false;
  bool map = false;
  try {
    opened = fs.open(path, cv::FileStorage::READ);
    map = opened && fs.root().isMap();
  } catch (const cv::Exception& e) {
    Fail(path, std::string("not a readable OpenCV YAML file: ") + e.err);
  } catch (const std::exception& e) {
    // OpenCV 4.6's parser also throws standard exceptions: an empty key in a flow map
    // ("{a: 1, : 2}") a std::length_error.
    Fail(path, std::string("not a readable OpenCV YAML file: OpenCV's parser failed with '") +
                   e.what() + "'");
  }
  if (!opened) Fail(path, "cannot open file");
  // Each key lookup asserts (a raw cv::Exception) unless the top level is a map.
  if (!map) {
    Fail(path, "the file must be a map of keys (image_width, image_height, ...), got " +
                   Describe(fs.root()));
  }
  return fs;
}

StereoCalibration LoadStereoCalibration(const std::string& path) {
  const cv::FileStorage fs = OpenStereoCalibrationFile(path);
  try {
    return ReadKeys(fs, path);
  } catch (const cv::Exception& e) {
    // A key lookup in a file of several documents, one of them not a map, asserts.
    Fail(path, "the file must be one map of keys (image_width, image_height, ...); OpenCV: " +
                   e.err);
  }
}

namespace {

StereoCalibration ReadKeys(const cv::FileStorage& fs, const std::string& path) {
  StereoCalibration c;
  const int width = ReadImageSide(fs, path, "image_width");
  const int height = ReadImageSide(fs, path, "image_height");
  c.size = cv::Size(width, height);
  const char* intrinsics_key = "camera_matrix";
  const char* baseline_key = "baseline";
  cv::Mat K = ReadMatrix(fs, path, "camera_matrix", 3, 3);
  if (!K.empty()) {
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) c.K(r, col) = K.at<double>(r, col);
    const cv::FileNode baseline = fs["baseline"];
    if (baseline.empty()) Fail(path, "key 'camera_matrix' given without 'baseline' (m)");
    if (!baseline.isReal() && !baseline.isInt()) {
      Fail(path, "key 'baseline' must be a number (m), got " + Describe(baseline));
    }
    c.baseline_m = static_cast<double>(baseline);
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
    intrinsics_key = "P1";
    baseline_key = "P2";
  }
  const auto [field, message] = FindProblem(c);
  if (!field.empty()) {
    const std::string key = field == "size.width"    ? "image_width"
                            : field == "size.height" ? "image_height"
                            : field == "baseline_m"  ? baseline_key
                                                     : intrinsics_key;
    Fail(path, "key '" + key + "': " + message);
  }
  return c;
}

}  // namespace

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
