// The hardware code path against emulated devices: frames through the BumbleBee2 conversion
// match what the simulator renders directly at 320x240 from the emulated robot's pose.
#include "emulated_rig.h"

#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace nbv::test {
namespace {

void AddBox(sim::StereoRenderer& renderer) {
  const int mesh =
      renderer.AddMesh(std::string(NBV_SOURCE_DIR) + "/assets/models/box4/box1.obj");
  renderer.AddInstance(mesh, Eigen::Isometry3d::Identity(), 1);
  const int ground = renderer.AddGroundPlane(3.0, 0.25, {0.8, 0.8, 0.8}, {0.3, 0.3, 0.3});
  renderer.AddInstance(ground, Eigen::Isometry3d::Identity(), 2);
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(EmulatedRig, HardwareFramesFollowTheEmulatedRobotAndMatchDirectRenders) {
  EmulatedRig rig(1.0, 0.0, AddBox);
  Backend& backend = *rig.backend;
  ASSERT_EQ(backend.kind(), BackendKind::kHw);
  const StereoCalibration& c320 = backend.camera().calibration();
  sim::StereoRenderer direct(c320);
  AddBox(direct);

  const StereoFrame at_start = backend.camera().Grab();
  backend.base().Execute(MakeRingAction(0.0, 0.35, 0.3, 1.0));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!backend.base().IsIdle() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(backend.base().IsIdle());
  const StereoFrame moved = backend.camera().Grab();
  ASSERT_EQ(moved.left.size(), cv::Size(320, 240));

  const Eigen::Isometry3d X_WC = rig.emulator->true_X_WB() * backend.X_BC();
  const sim::RenderedStereo reference = direct.Render(X_WC, {false, true});
  const double object_fraction = cv::countNonZero(reference.labels == 1) / double(reference.labels.total());
  ASSERT_GT(object_fraction, 0.05) << "the box should fill part of the view";
  const double err_left = MeanAbsDiff(moved.left, reference.left);
  const double err_right = MeanAbsDiff(moved.right, reference.right);
  const double err_start = MeanAbsDiff(at_start.left, reference.left);
  std::cout << "[ rig ] mean |hw - direct| left " << err_left << " right " << err_right
            << "; vs the start view " << err_start << "\n";
  // Debayering and the 2x area downsample differ from a direct 320x240 render only in
  // texture detail and edges; the view from the start pose differs much more.
  EXPECT_LT(err_left, 6.0);
  EXPECT_LT(err_right, 6.0);
  EXPECT_GT(err_start, 2 * err_left);
  // The odometry the agent would see agrees with the emulated truth.
  EXPECT_LT((backend.base().GetOdometry().X_WB.translation() -
             rig.emulator->true_X_WB().translation()).norm(), 0.003);
}

}  // namespace
}  // namespace nbv::test
