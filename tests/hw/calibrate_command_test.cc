// `nbv calibrate` on chessboard views the simulator's renderer draws from known poses: the
// renderer's intrinsics and baseline must come back.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "chessboard_views.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/sim/stereo_renderer.h"
#include "run_command.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
constexpr int kCols = 8, kRows = 6;
constexpr double kSquare = 0.03;

// A textured quad (OBJ + MTL + PNG) carrying the board; inner corner (0,0) at the origin,
// corners along +x and +y, the printed side facing +z.
std::string WriteBoardMesh(const fs::path& dir) {
  const int px = 32;
  cv::imwrite((dir / "board.png").string(), test::BoardTexture(kCols, kRows, px));
  std::ofstream(dir / "board.mtl") << "newmtl board\nKd 1 1 1\nmap_Kd board.png\n";
  const double x0 = -2 * kSquare, x1 = (kCols + 1) * kSquare;
  const double y0 = -2 * kSquare, y1 = (kRows + 1) * kSquare;
  std::ofstream obj(dir / "board.obj");
  obj << "mtllib board.mtl\n"
      << "v " << x0 << " " << y0 << " 0\nv " << x1 << " " << y0 << " 0\n"
      << "v " << x1 << " " << y1 << " 0\nv " << x0 << " " << y1 << " 0\n"
      // Texture row 0 (top) is board y0; OBJ's v runs upwards.
      << "vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\nvn 0 0 1\nusemtl board\n"
      << "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  return (dir / "board.obj").string();
}

// Left camera poses on the printed side, looking at the board centre from seeded directions.
std::vector<Eigen::Isometry3d> CameraPoses(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tilt(-0.5, 0.5), dist(0.55, 0.8), roll(-0.3, 0.3);
  const Eigen::Vector3d centre((kCols - 1) * kSquare / 2, (kRows - 1) * kSquare / 2, 0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d dir = (Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()) *
                                 Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d z_C = -dir;  // optical axis towards the board
    Eigen::Vector3d x_C = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z_C) * z_C).normalized();
    x_C = Eigen::AngleAxisd(roll(rng), z_C) * x_C;
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear().col(0) = x_C;
    X_WC.linear().col(1) = z_C.cross(x_C);
    X_WC.linear().col(2) = z_C;
    // Aim the rig's midpoint, not the left camera, at the board centre.
    X_WC.translation() = centre + dist(rng) * dir - 0.06 * x_C;
    poses.push_back(X_WC);
  }
  return poses;
}

TEST(NbvCalibrate, RecoversTheRenderersIntrinsicsAndBaseline) {
  const std::string calib_path =
      std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";
  const StereoCalibration truth = LoadStereoCalibration(calib_path);
  const fs::path dir = fs::path(testing::TempDir()) / "nbv_calibrate_views";
  fs::remove_all(dir);
  fs::create_directories(dir);
  sim::StereoRenderer renderer(truth);
  const int mesh = renderer.AddMesh(WriteBoardMesh(dir));
  renderer.AddInstance(mesh, Eigen::Isometry3d::Identity(), 1);
  int i = 0;
  for (const Eigen::Isometry3d& X_WC : CameraPoses(12, 11)) {
    const sim::RenderedStereo views = renderer.Render(X_WC, {false, false});
    char name[64];
    std::snprintf(name, sizeof(name), "left_%02d.png", i);
    cv::imwrite((dir / name).string(), views.left);
    std::snprintf(name, sizeof(name), "right_%02d.png", i);
    cv::imwrite((dir / name).string(), views.right);
    ++i;
  }
  const std::string out = (dir / "calib.yaml").string();
  const auto r = test::RunCommand(std::string(NBV_EXE) + " calibrate --left '" + dir.string() +
                                  "/left_*.png' --right '" + dir.string() +
                                  "/right_*.png' --board 8x6 --square 0.03 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::cout << r.output;
  EXPECT_NE(r.output.find("RMS reprojection error"), std::string::npos) << r.output;

  cv::FileStorage f(out, cv::FileStorage::READ);
  cv::Mat M1, M2, T;
  double rms = -1;
  int used = 0;
  f["M1"] >> M1;
  f["M2"] >> M2;
  f["T"] >> T;
  f["rms_px"] >> rms;
  f["pairs_used"] >> used;
  ASSERT_FALSE(M1.empty());
  EXPECT_GE(used, 10);
  EXPECT_LT(rms, 0.3);
  EXPECT_LT(std::abs(M1.at<double>(0, 0) - truth.fx()) / truth.fx(), 0.01);
  EXPECT_LT(std::abs(M1.at<double>(1, 1) - truth.fy()) / truth.fy(), 0.01);
  EXPECT_NEAR(M1.at<double>(0, 2), truth.cx(), 2.0);
  EXPECT_NEAR(M1.at<double>(1, 2), truth.cy(), 2.0);
  EXPECT_LT(std::abs(M2.at<double>(0, 0) - truth.fx()) / truth.fx(), 0.01);
  EXPECT_NEAR(cv::norm(T), truth.baseline_m, 0.01 * truth.baseline_m);
  // The file is what core and the camera read.
  const StereoCalibration loaded = LoadStereoCalibration(out);
  EXPECT_NEAR(loaded.baseline_m, truth.baseline_m, 0.01 * truth.baseline_m);
  EXPECT_EQ(loaded.size, truth.size);
}

TEST(NbvCalibrate, BadArgumentsAreClearErrors) {
  const std::string exe = std::string(NBV_EXE) + " calibrate ";
  auto r = test::RunCommand(exe + "--left '/tmp/nbv_none_*/l*.png' --right x --board 9x6 "
                                  "--square 0.02 --out /tmp/nbv_unused.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/tmp/nbv_none_*/l*.png"), std::string::npos) << r.output;
  r = test::RunCommand(exe + "--left a --right b --board 9by6 --square 0.02 --out /tmp/x.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("9by6"), std::string::npos) << r.output;
  r = test::RunCommand(exe + "--left a --right b --board 9x6 --out /tmp/x.yaml");  // no --square
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--square"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
