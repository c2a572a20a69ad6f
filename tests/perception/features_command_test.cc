// `nbv features`: the stereo pipeline on image files, run as a user runs it.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "run_command.h"
#include "synthetic_stereo.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using test::RunCommand;

class FeaturesCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(NBV_BINARY_DIR) / "test_output" / "features_command";
    fs::create_directories(dir_);
    calib_path_ = std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";
    calib_ = test::Bumblebee320();
    // A textured plane facing the camera at 0.8 m: d = fx b / 0.8.
    const test::TexturedPlane plane = test::TexturedPlane::Make(
        test::MakeTexture(600, 21), Eigen::Vector3d(0, 0, 0.8), 1.2, 0.0);
    const StereoFrame frame = test::RenderPlanePair(plane, calib_);
    left_ = (dir_ / "left.png").string();
    right_ = (dir_ / "right.png").string();
    ASSERT_TRUE(cv::imwrite(left_, frame.left));
    ASSERT_TRUE(cv::imwrite(right_, frame.right));
  }

  // The CSV's rows split into cells; the header is checked separately.
  static std::vector<std::vector<std::string>> ReadCsv(const std::string& path,
                                                       std::string* header) {
    std::ifstream in(path);
    std::getline(in, *header);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (!line.empty() && line.back() == ',') cells.push_back("");
      rows.push_back(cells);
    }
    return rows;
  }

  std::string Nbv(const std::string& args) const { return std::string(NBV_EXE) + " features " + args; }

  fs::path dir_;
  std::string calib_path_, left_, right_;
  StereoCalibration calib_;
};

TEST_F(FeaturesCommand, WritesTriangulatedFeaturesAndPrintsTheCount) {
  const std::string out = (dir_ / "with_calib.csv").string();
  const auto r = RunCommand(Nbv("--left " + left_ + " --right " + right_ + " --calib " +
                                calib_path_ + " --out " + out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string header;
  const auto rows = ReadCsv(out, &header);
  EXPECT_EQ(header, "u,v,disparity,x,y,z");
  ASSERT_GT(rows.size(), 50u);
  EXPECT_NE(r.output.find(std::to_string(rows.size()) + " stereo features"), std::string::npos)
      << r.output;
  int near_plane = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 6u);
    const double u = std::stod(row[0]), v = std::stod(row[1]), d = std::stod(row[2]);
    const double x = std::stod(row[3]), y = std::stod(row[4]), z = std::stod(row[5]);
    // x, y, z are the triangulation of u, v, d with the calibration file's numbers.
    EXPECT_NEAR(z, calib_.fx() * calib_.baseline_m / d, 1e-6);
    EXPECT_NEAR(x, (u - calib_.cx()) * z / calib_.fx(), 1e-6);
    EXPECT_NEAR(y, (v - calib_.cy()) * z / calib_.fy(), 1e-6);
    if (std::abs(z - 0.8) < 0.01) ++near_plane;
  }
  EXPECT_GT(near_plane, static_cast<int>(rows.size() * 9 / 10)) << "points off the plane at 0.8 m";
}

TEST_F(FeaturesCommand, WithoutCalibrationLeavesXyzEmpty) {
  const std::string out = (dir_ / "no_calib.csv").string();
  const auto r = RunCommand(Nbv("--left " + left_ + " --right " + right_ + " --out " + out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string header;
  const auto rows = ReadCsv(out, &header);
  EXPECT_EQ(header, "u,v,disparity,x,y,z");
  ASSERT_GT(rows.size(), 50u);
  const double expected_d = calib_.fx() * calib_.baseline_m / 0.8;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 6u);
    EXPECT_TRUE(row[3].empty() && row[4].empty() && row[5].empty());
    EXPECT_NEAR(std::stod(row[2]), expected_d, 2.0);
  }
}

TEST_F(FeaturesCommand, MissingFileIsNamed) {
  const std::string missing = (dir_ / "nope.png").string();
  const auto r = RunCommand(Nbv("--left " + missing + " --right " + right_ + " --out " +
                                (dir_ / "x.csv").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
}

TEST_F(FeaturesCommand, ImagesOfDifferentSizesAreNamed) {
  const std::string small = (dir_ / "small.png").string();
  ASSERT_TRUE(cv::imwrite(small, cv::Mat(120, 160, CV_8UC1, cv::Scalar(50))));
  const auto r = RunCommand(Nbv("--left " + left_ + " --right " + small + " --out " +
                                (dir_ / "x.csv").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("320x240"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("160x120"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(small), std::string::npos) << r.output;
}

TEST_F(FeaturesCommand, CalibrationOfAnotherSizeIsNamed) {
  const std::string calib640 = std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_640x480.yaml";
  const auto r = RunCommand(Nbv("--left " + left_ + " --right " + right_ + " --calib " +
                                calib640 + " --out " + (dir_ / "x.csv").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(calib640), std::string::npos) << r.output;
}

TEST_F(FeaturesCommand, NotAnImageIsNamed) {
  const std::string text = (dir_ / "text.png").string();
  std::ofstream(text) << "not an image";
  const auto r = RunCommand(Nbv("--left " + text + " --right " + right_ + " --out " +
                                (dir_ / "x.csv").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
