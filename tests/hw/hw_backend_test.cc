// HwBackend: Er1Base + a camera + wall clock, against the ER-1 emulator and an emulated
// BumbleBee2 fed with RAW16 frames (the real camera's conversion path).
#include "nbv/hw/hw_backend.h"

#include <filesystem>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "compare_matrices.h"
#include "nbv/hw/er1_emulator.h"
#include "nbv/hw/raw16_stereo_camera.h"

namespace nbv::hw {
namespace {

const std::string kCalibration =
    std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";

HwBackendOptions TestOptions(const Er1Emulator& emulator) {
  HwBackendOptions o;
  o.base.er1.serial.path = emulator.port_path();
  o.base.er1.reply_timeout_s = 0.6;  // generous: test machines are loaded
  o.base.handle_stop_signals = false;
  o.camera.calibration_path = kCalibration;
  return o;
}

cv::Mat Pattern(int seed) {
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  cv::Mat small(24, 32, CV_8UC3);
  rng.fill(small, cv::RNG::UNIFORM, 0, 255);
  cv::resize(small, img, img.size(), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 4.0);
  return img;
}

CameraFactory EmulatedBumblebee2(const cv::Mat& left, const cv::Mat& right, int* grabs) {
  return [=](const Clock& clock) {
    Bumblebee2FrameOptions frame;
    frame.tile = BayerTile::kGRBG;
    Raw16Source source = [=] {
      ++*grabs;
      return Raw16Frame{MakeBumblebee2Raw16(left, right, frame), left.cols, left.rows};
    };
    return MakeRaw16StereoCamera(source, frame, kCalibration, &clock);
  };
}

TEST(HwBackendOptions, CameraMountMatchesTheSimulatorsConvention) {
  HwBackendOptions o;
  o.camera_height_m = 0.4;
  const Eigen::Isometry3d X_BC = o.X_BC();
  EXPECT_TRUE(test::CompareMatrices(X_BC.linear().col(2), Eigen::Vector3d::UnitY(), 1e-12));  // z_C = y_B
  EXPECT_TRUE(test::CompareMatrices(X_BC.linear().col(0), Eigen::Vector3d::UnitX(), 1e-12));  // x_C = x_B
  EXPECT_TRUE(test::CompareMatrices(X_BC.linear().col(1), -Eigen::Vector3d::UnitZ(), 1e-12)); // y_C down
  EXPECT_NEAR(X_BC.translation().z(), 0.4, 1e-12);
  o.camera.calibration_path = kCalibration;
  EXPECT_NO_THROW(o.Validate());
  o.camera_height_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(HwBackend, MissingCameraFailsClearlyBeforeTheRobotIsTouched) {
  for (const auto& entry : std::filesystem::directory_iterator("/dev")) {
    if (entry.path().filename().string().rfind("fw", 0) == 0) GTEST_SKIP() << "a 1394 bus exists";
  }
  Er1Emulator emulator;
  try {
    MakeHwBackend(TestOptions(emulator));
    FAIL() << "made a hardware backend without a camera";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("BumbleBee2 camera"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(emulator.log().empty());
}

TEST(HwBackend, DrivesTheEmulatedEr1AndGrabsConvertedFrames) {
  Er1Emulator emulator;
  const cv::Mat left = Pattern(1), right = Pattern(2);
  int grabs = 0;
  {
    std::unique_ptr<Backend> backend =
        MakeHwBackend(TestOptions(emulator), EmulatedBumblebee2(left, right, &grabs));
    EXPECT_EQ(backend->kind(), BackendKind::kHw);
    EXPECT_FALSE(backend->TrueX_WB().has_value());  // hardware knows no ground truth
    EXPECT_FALSE(backend->TrueX_WO().has_value());

    const StereoFrame frame = backend->camera().Grab();
    EXPECT_EQ(grabs, 1);
    ASSERT_EQ(frame.left.size(), cv::Size(320, 240));
    EXPECT_NEAR(backend->camera().calibration().baseline_m, 0.120022, 1e-12);
    cv::Mat expected_left, diff;
    cv::resize(left, expected_left, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
    cv::absdiff(frame.left, expected_left, diff);
    EXPECT_LT(cv::mean(diff)[0], 3.0);  // the left image, not the right one
    EXPECT_LE(frame.stamp_s, backend->clock().Now());

    backend->base().Execute(MakeRingAction(0.0, 1.0, 0.1, 1.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_FALSE(emulator.motors_stopped());
    EXPECT_GT(backend->base().GetOdometry().ring_angle_rad, 0.0);
  }
  // Destroying the backend mid-action stops the robot.
  EXPECT_TRUE(emulator.motors_stopped());
}

}  // namespace
}  // namespace nbv::hw
