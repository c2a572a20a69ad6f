#include <filesystem>
#include <fstream>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "run_command.h"

namespace nbv {
namespace {

using test::RunCommand;

TEST(NbvCli, DoctorSucceedsAndReportsOffscreenGl) {
  const auto r = RunCommand(std::string(NBV_EXE) + " doctor");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Bullet"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OpenCV"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("renderer"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("llvmpipe"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("libdc1394"), std::string::npos) << r.output;
}

// An experiment config of the box4 set (calibration and everything else default).
std::string Box4Config(const std::string& body) {
  return "models: " + std::string(NBV_SOURCE_DIR) + "/assets/models/box4/models.yaml\n" + body;
}

// nbv render: a box4 scene with the robot driving; every frame's files and true poses.
TEST(NbvCli, RenderWritesStereoDepthLabelsAndPosesPerFrame) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nbv_cli_render";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.yaml")
      << Box4Config(
             "true_model: box3\ncamera: {rate_hz: 15}\nsim:\n  operator: {policy: random_walk}\n");
  const auto r = RunCommand(std::string(NBV_EXE) + " render " + (dir / "scene.yaml").string() +
                            " --out " + (dir / "out").string() +
                            " --frames 3 --drive-to 0.5 --speed 0.3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int i = 0; i < 3; ++i) {
    const std::string n = "000" + std::to_string(i);
    const cv::Mat left = cv::imread((dir / "out" / ("left_" + n + ".png")).string());
    const cv::Mat right = cv::imread((dir / "out" / ("right_" + n + ".png")).string());
    const cv::Mat depth =
        cv::imread((dir / "out" / ("depth_mm_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat labels =
        cv::imread((dir / "out" / ("labels_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(left.size(), cv::Size(320, 240)) << n;
    ASSERT_EQ(right.size(), cv::Size(320, 240)) << n;
    ASSERT_EQ(depth.type(), CV_16U) << n;
    ASSERT_EQ(labels.type(), CV_8U) << n;
    // The object (label 1) is in view at about 1 m (the ring radius) minus its half depth.
    const int u = 160, v = 120;
    EXPECT_EQ(labels.at<uchar>(v, u), 1) << n;
    EXPECT_NEAR(depth.at<unsigned short>(v, u), 850, 80) << n;
  }
  std::ifstream poses(dir / "out" / "poses.csv");
  std::string line;
  int lines = 0;
  while (std::getline(poses, line)) ++lines;
  EXPECT_EQ(lines, 4);  // header + 3 frames
}

// The paper's experiment config drives nbv render as it drives nbv run: the stereo pair,
// depth and labels of the paper scene (box2 at the ring centre, the robot on the 1 m ring).
TEST(NbvCli, RenderTakesTheExperimentConfig) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / "nbv_cli_render_paper";
  fs::remove_all(out);
  const auto r = RunCommand(std::string(NBV_EXE) + " render " + NBV_SOURCE_DIR +
                            "/experiments/configs/paper_box4.yaml --out " + out.string() +
                            " --frames 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("box2"), std::string::npos) << r.output;
  for (const char* n : {"0000", "0001"}) {
    const std::string tag = std::string(" frame ") + n;
    for (const char* side : {"left_", "right_"}) {
      const cv::Mat image = cv::imread((out / (side + std::string(n) + ".png")).string());
      ASSERT_EQ(image.size(), cv::Size(320, 240)) << side << tag;
      cv::Scalar mean, sigma;
      cv::meanStdDev(image, mean, sigma);
      EXPECT_GT(sigma[0], 5.0) << side << tag << ": a flat image, not a scene";
    }
    const cv::Mat depth =
        cv::imread((out / ("depth_mm_" + std::string(n) + ".png")).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat labels =
        cv::imread((out / ("labels_" + std::string(n) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.size(), cv::Size(320, 240)) << tag;
    ASSERT_EQ(depth.type(), CV_16U) << tag;
    ASSERT_EQ(labels.size(), cv::Size(320, 240)) << tag;
    ASSERT_EQ(labels.type(), CV_8U) << tag;
    // The object in the middle of the view, nearer than the 1 m ring centre.
    EXPECT_EQ(labels.at<uchar>(120, 160), 1) << tag;
    EXPECT_GT(cv::countNonZero(labels == 1), 1000) << tag;
    EXPECT_NEAR(depth.at<unsigned short>(120, 160), 850, 100) << tag;
  }
}

TEST(NbvCli, RenderIsByteIdenticalAcrossProcesses) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nbv_cli_render_twice";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.yaml")
      << Box4Config(
             "true_model: box1\nseed: 5\ncamera: {rate_hz: 15}\n"
             "sim:\n  operator: {policy: random_walk}\n");
  for (const char* out : {"a", "b"}) {
    const auto r = RunCommand(std::string(NBV_EXE) + " render " + (dir / "scene.yaml").string() +
                              " --out " + (dir / out).string() +
                              " --frames 2 --drive-to -0.5 --speed 0.3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* f : {"left_0001.png", "right_0001.png", "depth_mm_0001.png", "poses.csv"}) {
    const std::string a = bytes(dir / "a" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == bytes(dir / "b" / f)) << f << " differs between two runs";
  }
}

TEST(NbvCli, RenderWithABadConfigNamesFileAndLine) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nbv_cli_render_bad";
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << Box4Config("true_model: box1\nring:\n  radius_m: wide\n");
  const auto r = RunCommand(std::string(NBV_EXE) + " render " + (dir / "bad.yaml").string() +
                            " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "bad.yaml").string() + ":4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ring.radius_m"), std::string::npos) << r.output;
}

// A render config of the old schema (its own sim.model_set) is told what to write now.
TEST(NbvCli, RenderWithAnOldRenderConfigSaysWhatToWriteNow) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nbv_cli_render_old";
  fs::create_directories(dir);
  std::ofstream(dir / "old.yaml")
      << "sim:\n  model_set: " << NBV_SOURCE_DIR << "/assets/models/box4/models.yaml\n"
      << "  true_model: box3\n";
  const auto r = RunCommand(std::string(NBV_EXE) + " render " + (dir / "old.yaml").string() +
                            " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "old.yaml").string() + ":2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("experiment config"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("models: SET.yaml"), std::string::npos) << r.output;
}

TEST(NbvCli, NoSubcommandIsAnError) {
  const auto r = RunCommand(std::string(NBV_EXE));
  EXPECT_NE(r.exit_code, 0) << r.output;
}

TEST(NbvCli, UnknownSubcommandIsAnError) {
  const auto r = RunCommand(std::string(NBV_EXE) + " fly-to-the-moon");
  EXPECT_NE(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace nbv


namespace nbv {
namespace {

TEST(NbvCli, TrainFromAnExperimentConfigWritesItsDatabase) {
  const std::string db = std::string(NBV_BINARY_DIR) + "/test_runs/train_from_config.nbvdb";
  std::remove(db.c_str());
  const auto r = test::RunCommand(std::string(NBV_EXE) + " train " + NBV_SOURCE_DIR +
                                  "/experiments/configs/paper_box4.yaml --quiet --set training.views=4"
                                  " --set training.distances_m=[1.0] --out " + db);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 models"), std::string::npos) << r.output;
  FILE* f = std::fopen(db.c_str(), "rb");
  ASSERT_NE(f, nullptr) << db;
  std::fclose(f);
}

TEST(NbvCli, TrainNeedsAConfigOrAModelSet) {
  const auto r = test::RunCommand(std::string(NBV_EXE) + " train --out /tmp/x.nbvdb");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("CONFIG or --models"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
