#include "nbv/core/stereo_calibration.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "compare_matrices.h"

namespace nbv {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nbv_calib_test_" + name)).string();
}

StereoCalibration Bumblebee320() {
  StereoCalibration c;
  c.K << 256.08, 0, 168.2, 0, 256.08, 125.6, 0, 0, 1;
  c.baseline_m = 0.120022;
  c.size = cv::Size(320, 240);
  return c;
}

TEST(StereoCalibration, SaveThenLoadRoundTrips) {
  const std::string path = TempPath("roundtrip.yaml");
  SaveStereoCalibration(Bumblebee320(), path);
  const StereoCalibration loaded = LoadStereoCalibration(path);
  EXPECT_TRUE(test::CompareMatrices(loaded.K, Bumblebee320().K, 1e-12));
  EXPECT_DOUBLE_EQ(loaded.baseline_m, 0.120022);
  EXPECT_EQ(loaded.size, cv::Size(320, 240));
}

TEST(StereoCalibration, ShippedBumblebeeFileLoads) {
  const StereoCalibration c =
      LoadStereoCalibration(std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml");
  EXPECT_EQ(c.size, cv::Size(320, 240));
  EXPECT_NEAR(c.fx(), 256.0, 1.0);
  EXPECT_NEAR(c.baseline_m, 0.12, 1e-3);
}

TEST(StereoCalibration, BaselineFromRectifiedProjectionMatrices) {
  // OpenCV stereoRectify convention: P2 = [K | (-fx * b, 0, 0)].
  const std::string path = TempPath("p1p2.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "P1" << (cv::Mat_<double>(3, 4) << 500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0);
    fs << "P2" << (cv::Mat_<double>(3, 4) << 500, 0, 320, -60, 0, 500, 240, 0, 0, 0, 1, 0);
  }
  const StereoCalibration c = LoadStereoCalibration(path);
  EXPECT_NEAR(c.baseline_m, 0.12, 1e-12);
  EXPECT_DOUBLE_EQ(c.fx(), 500.0);
}

TEST(StereoCalibration, MissingFileErrorNamesThePath) {
  try {
    LoadStereoCalibration("/nonexistent/calib.yaml");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/calib.yaml"), std::string::npos) << e.what();
  }
}

TEST(StereoCalibration, NegativeBaselineIsRejectedWithItsValue) {
  const std::string path = TempPath("negative.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 320 << "image_height" << 240;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 256, 0, 160, 0, 256, 120, 0, 0, 1);
    fs << "baseline" << -0.12;
  }
  try {
    LoadStereoCalibration(path);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("baseline_m"), std::string::npos) << what;
    EXPECT_NE(what.find("-0.12"), std::string::npos) << what;
  }
}

TEST(StereoCalibration, MissingKeyIsNamed) {
  const std::string path = TempPath("nokey.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 320;
  }
  try {
    LoadStereoCalibration(path);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("image_height"), std::string::npos) << e.what();
  }
}

// A calibration file as text, so that keys can have any YAML type.
std::string WriteCalibration(const std::string& name, const std::string& width,
                             const std::string& height, const std::string& fx,
                             const std::string& baseline) {
  const std::string path = TempPath(name);
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: " << width << "\nimage_height: " << height
                      << "\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                      << "   data: [ " << fx << ", 0., 160., 0., 256., 120., 0., 0., 1. ]\n"
                      << "baseline: " << baseline << "\n";
  return path;
}

// Every fragment must be in the message of the runtime_error that loading `path` throws.
void ExpectLoadError(const std::string& path, std::initializer_list<std::string> fragments) {
  try {
    LoadStereoCalibration(path);
    ADD_FAILURE() << path << ": expected an exception";
  } catch (const std::runtime_error& e) {
    for (const std::string& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "'" << f << "' missing from: " << e.what();
    }
  }
}

TEST(StereoCalibration, PlausibleFileLoads) {
  EXPECT_NO_THROW(LoadStereoCalibration(WriteCalibration("ok.yaml", "320", "240", "256.", "0.12")));
}

TEST(StereoCalibration, PhysicallyAbsurdValuesNameFileKeyValueAndRange) {
  const std::string baseline = WriteCalibration("baseline.yaml", "320", "240", "256.", "1e12");
  ExpectLoadError(baseline, {baseline, "key 'baseline'", "1e+12", "[0.005, 5] m"});
  const std::string fx = WriteCalibration("fx.yaml", "320", "240", "1e-300", "0.12");
  ExpectLoadError(fx, {fx, "key 'camera_matrix'", "fx = 1e-300", "field of view of 1 to 170 deg"});
  const std::string tiny = WriteCalibration("tiny.yaml", "1", "1", "256.", "0.12");
  ExpectLoadError(tiny, {tiny, "key 'image_width'", "size.width = 1", "[32, 16384] px"});
}

TEST(StereoCalibration, KeysOfTheWrongTypeAreNamedWithWhatTheyHold) {
  const std::string baseline = WriteCalibration("baseline_text.yaml", "320", "240", "256.", "wide");
  ExpectLoadError(baseline, {baseline, "key 'baseline' must be a number", "'wide'"});
  // A width given as text was read as 2147483647 and failed later as "size -2x240".
  const std::string width = WriteCalibration("width_text.yaml", "wide", "240", "256.", "0.12");
  ExpectLoadError(width, {width, "key 'image_width' must be an integer", "'wide'"});
  const std::string real = WriteCalibration("width_real.yaml", "320.5", "240", "256.", "0.12");
  ExpectLoadError(real, {real, "key 'image_width' must be an integer", "320.5"});
}

TEST(StereoCalibration, TextOpenCvCannotParseSafelyIsRejectedBeforeOpenCvReadsIt) {
  // A second document after '...' starting with '-': OpenCV 4.6's parser never returns.
  const std::string hang = TempPath("hang.yaml");
  std::ofstream(hang) << "%YAML:1.0\n---\nimage_width: 320\n...\n-x\n";
  ExpectLoadError(hang, {hang, "line 4: '...' ends the YAML document"});
  // An empty key inside a flow map passes the line check; OpenCV 4.6 throws
  // std::length_error on it, which becomes an error naming the file.
  const std::string empty_key = TempPath("empty_key.yaml");
  std::ofstream(empty_key) << "%YAML:1.0\n---\nimage_width: 320\nP1: {a: 1, : 2}\n";
  ExpectLoadError(empty_key, {empty_key, "not a readable OpenCV YAML file",
                              "OpenCV's parser failed with 'basic_string::_M_create'"});
}

TEST(StereoCalibration, ValidateChecksTheSameRanges) {
  StereoCalibration c = Bumblebee320();
  EXPECT_NO_THROW(c.Validate());
  c.baseline_m = 1e12;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = Bumblebee320();
  c.K(0, 0) = 1e-300;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = Bumblebee320();
  c.size = cv::Size(1, 1);
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = Bumblebee320();
  c.K(1, 2) = std::numeric_limits<double>::quiet_NaN();
  try {
    c.Validate();
    ADD_FAILURE() << "a NaN in K was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("K(1, 2) = nan"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nbv
