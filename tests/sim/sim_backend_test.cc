// SimBackend: a real Bullet world and real OSMesa rendering of the box4 scene.
#include "nbv/sim/sim_backend.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "nbv/core/ring_follower.h"
#include "nbv/experiments/model_set_yaml.h"

namespace nbv::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

SimOptions Box4Options(int model = 0) {
  SimOptions options;
  options.model_set = experiments::LoadModelSet(DefaultBox4ModelSetPath());
  options.true_model_index = model;
  return options;
}


TEST(SimBackend, SameSeedGivesIdenticalImagesAndPoses) {
  SimOptions options = Box4Options(1);
  options.operator_policy.kind = OperatorKind::kRandomWalk;
  auto run = [&](std::uint64_t seed) {
    options.seed = seed;
    SimBackend backend(options);
    backend.base().Execute(MakeRingAction(0.0, 0.6, 0.3, options.ring_radius_m));
    std::vector<StereoFrame> frames;
    for (int i = 0; i < 8; ++i) frames.push_back(backend.camera().Grab());
    return std::make_tuple(frames, *backend.TrueX_WO(), *backend.TrueX_WB(),
                           backend.base().GetOdometry());
  };
  const auto [frames_a, X_WO_a, X_WB_a, odo_a] = run(7);
  const auto [frames_b, X_WO_b, X_WB_b, odo_b] = run(7);
  const auto [frames_c, X_WO_c, X_WB_c, odo_c] = run(8);
  ASSERT_EQ(frames_a.size(), frames_b.size());
  for (size_t i = 0; i < frames_a.size(); ++i) {
    EXPECT_EQ(cv::norm(frames_a[i].left, frames_b[i].left, cv::NORM_INF), 0) << i;
    EXPECT_EQ(cv::norm(frames_a[i].right, frames_b[i].right, cv::NORM_INF), 0) << i;
    EXPECT_EQ(frames_a[i].stamp_s, frames_b[i].stamp_s);
  }
  EXPECT_TRUE(X_WO_a.isApprox(X_WO_b, 0.0));
  EXPECT_TRUE(X_WB_a.isApprox(X_WB_b, 0.0));
  EXPECT_EQ(odo_a.left_wheel_m, odo_b.left_wheel_m);
  // Another seed: other pixel noise, another operator walk, other odometry noise.
  EXPECT_GT(cv::norm(frames_a.back().left, frames_c.back().left, cv::NORM_L1), 0);
  EXPECT_FALSE(X_WO_a.isApprox(X_WO_c, 1e-9));
  EXPECT_NE(odo_a.left_wheel_m, odo_c.left_wheel_m);
}

TEST(SimBackend, PixelNoiseHasTheConfiguredSigma) {
  SimOptions options = Box4Options();
  options.pixel_noise_sigma = 3.0;
  SimBackend backend(options);
  const StereoFrame frame = backend.camera().Grab();
  cv::Mat clean, noisy;
  backend.last_render().left.convertTo(clean, CV_32F);
  frame.left.convertTo(noisy, CV_32F);
  // Only pixels away from saturation, where the noise is not clipped.
  cv::Mat diff = noisy - clean;
  cv::Mat mask = (backend.last_render().left > 15) & (backend.last_render().left < 240);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev, mask.reshape(1));
  EXPECT_NEAR(stddev[0], 3.0, 0.15);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
}

TEST(SimBackend, CameraLooksAtTheObjectFromTheRing) {
  SimOptions options = Box4Options();
  options.pixel_noise_sigma = 0;
  SimBackend backend(options);
  const StereoFrame frame = backend.camera().Grab();
  const cv::Mat labels = backend.last_render().labels;
  const double object_fraction =
      cv::countNonZero(labels == SimBackend::kLabelObject) / double(labels.total());
  std::cout << "object covers " << 100 * object_fraction << " % of the left image\n";
  EXPECT_GT(object_fraction, 0.08);
  // The object's centre projects near the image centre column.
  const Eigen::Vector3d p_C = backend.TrueX_WC().inverse() * (*backend.TrueX_WO() *
                                                              Eigen::Vector3d(0, 0, 0.2));
  EXPECT_NEAR(p_C.x() / p_C.z(), 0.0, 1e-6);
  EXPECT_NEAR(p_C.z(), options.ring_radius_m, 1e-6);
  EXPECT_EQ(frame.left.size(), cv::Size(320, 240));
}

TEST(SimBackend, RingActionEndsWithinTwoCentimetresOfTheTarget) {
  SimOptions options = Box4Options();
  options.pixel_noise_sigma = 0;
  for (bool truth : {true, false}) {
    options.follow_true_pose = truth;
    options.odometry = OdometryNoiseOptions{0, 0, 0.5, 0, 0};  // perfect odometry
    SimBackend backend(options);
    for (double target : {1.2, -0.7, 2.5}) {
      const double from = backend.base().GetOdometry().ring_angle_rad;
      backend.base().Execute(MakeRingAction(from, target, 0.3, options.ring_radius_m));
      int frames = 0;
      while (!backend.base().IsIdle() && frames < 600) {
        backend.Advance(0.1);
        ++frames;
      }
      ASSERT_TRUE(backend.base().IsIdle()) << "action to " << target << " did not finish";
      backend.Advance(0.5);  // let the motors stop
      const Eigen::Vector3d p = backend.TrueX_WB()->translation();
      const Eigen::Vector3d target_W(std::cos(target), std::sin(target), 0.0);
      const double error = (p - options.ring_radius_m * target_W).norm();
      std::cout << "ring action to " << target << " rad (follow truth " << truth
                << "): ends " << 100 * error << " cm from the target\n";
      EXPECT_LT(error, 0.02);
      // Still facing the ring centre: camera axis through the origin.
      const Eigen::Isometry3d X_WC = backend.TrueX_WC();
      const Eigen::Vector3d to_centre = -X_WC.translation().normalized();
      EXPECT_GT(X_WC.linear().col(2).head<2>().normalized().dot(to_centre.head<2>().normalized()),
                std::cos(0.05));
    }
  }
}

TEST(SimBackend, WithDefaultOdometryNoiseTheActionEndsWhereOdometryThinks) {
  // Steering from noisy odometry (as on hardware): the follower stops on the target by its
  // own estimate; the true position is off by the odometry drift, which the noise model
  // bounds (slip ~1 %, scale ~0.2 %: a few cm over a metre).
  SimOptions options = Box4Options();
  options.pixel_noise_sigma = 0;
  SimBackend backend(options);
  const double target = 1.0;
  backend.base().Execute(MakeRingAction(0.0, target, 0.3, options.ring_radius_m));
  while (!backend.base().IsIdle()) backend.Advance(0.1);
  backend.Advance(0.5);
  const Odometry odo = backend.base().GetOdometry();
  const Eigen::Vector3d p = backend.TrueX_WB()->translation();
  const double true_error =
      (p - options.ring_radius_m * Eigen::Vector3d(std::cos(target), std::sin(target), 0)).norm();
  std::cout << "default odometry noise, 1 m along the ring: odometry angle error "
            << odo.ring_angle_rad - target << " rad, true position error " << 100 * true_error
            << " cm\n";
  EXPECT_LT(std::abs(odo.ring_angle_rad - target), 0.01);
  EXPECT_GT(true_error, 1e-3);
  EXPECT_LT(true_error, 0.05);
}

TEST(SimBackend, OdometryErrorIsNonZeroAndWithinTheNoiseModel) {
  SimOptions options = Box4Options();
  options.pixel_noise_sigma = 0;
  options.follow_true_pose = true;
  options.odometry.slip_mean = 0.02;
  options.odometry.slip_sigma = 0.005;
  options.odometry.encoder_sigma_m_per_sqrt_m = 0.002;
  options.odometry.scale_sigma = 0.002;
  SimBackend backend(options);
  backend.base().Execute(MakeRingAction(0.0, 1.5, 0.3, options.ring_radius_m));
  while (!backend.base().IsIdle()) backend.Advance(0.1);
  backend.Advance(0.5);
  const Odometry odo = backend.base().GetOdometry();
  const double true_angle = RingFollower::RingAngle(*backend.TrueX_WB(), 0.0);
  const double travelled = 1.5 * options.ring_radius_m;  // metres along the ring
  const double position_error =
      (odo.X_WB.translation() - backend.TrueX_WB()->translation()).norm();
  std::cout << "after " << travelled << " m: odometry ring angle " << odo.ring_angle_rad
            << " vs true " << true_angle << ", position error " << 100 * position_error
            << " cm\n";
  EXPECT_GT(position_error, 1e-4);
  // Slip makes the encoders over-count: odometry runs ahead of the truth by about
  // slip_mean of the distance; bound it by 3x (slip + 3 scale sigma + encoder noise).
  const double angle_error = odo.ring_angle_rad - true_angle;
  EXPECT_GT(angle_error, 0.0);
  const double bound = 3.0 * (0.02 + 3 * 0.002) * travelled / options.ring_radius_m +
                       3.0 * 0.002 * std::sqrt(travelled);
  EXPECT_LT(std::abs(angle_error), bound);
  EXPECT_GT(std::abs(angle_error), 0.2 * 0.02 * 1.5);
  // Wheel distances: encoders count the motors, about travelled * (1 + slip) on average.
  const double mean_wheel = (odo.left_wheel_m + odo.right_wheel_m) / 2.0;
  EXPECT_NEAR(mean_wheel, travelled / (1 - 0.02), 0.02 * travelled);
}

// Whether the distinguishing face (normal n_O, centre c_O) of the object faces the camera
// and its centre projects into the image.
bool FaceInView(const SimBackend& backend, const Eigen::Vector3d& n_O, const Eigen::Vector3d& c_O) {
  const Eigen::Isometry3d X_WO = *backend.TrueX_WO();
  const Eigen::Isometry3d X_WC = backend.TrueX_WC();
  const Eigen::Vector3d c_W = X_WO * c_O;
  const Eigen::Vector3d n_W = X_WO.linear() * n_O;
  return n_W.dot(X_WC.translation() - c_W) > 0.0;
}

TEST(SimBackend, AdversarialOperatorKeepsTheDistinguishingFaceFromAStaticRobot) {
  SimOptions options = Box4Options(2);
  options.pixel_noise_sigma = 0;
  options.operator_policy.kind = OperatorKind::kAdversarial;
  // Start with the distinguishing face (+x of O) turned 80 degrees away from the robot's
  // line of sight: it is visible, the operator must turn it away and keep it there.
  options.robot_start_angle_rad = 0.0;  // robot on +x
  options.base_yaw_rad = 1.4;
  SimBackend backend(options);
  const Eigen::Vector3d n_O(1, 0, 0), c_O(0.15, 0, 0.2);
  EXPECT_TRUE(FaceInView(backend, n_O, c_O));
  const double turn_time = (kPi / 2) / options.operator_policy.max_turn_rate_radps;
  backend.Advance(turn_time);
  int visible_frames = 0, distinct_pixels = 0;
  for (int i = 0; i < 150; ++i) {  // 10 s of frames
    backend.camera().Grab();
    if (FaceInView(backend, n_O, c_O)) ++visible_frames;
    // Rendered check: no object pixel lies on the face's plane x_O = 0.15.
    const RenderedStereo& r = backend.last_render();
    const Eigen::Isometry3d X_OC = backend.TrueX_WO()->inverse() * backend.TrueX_WC();
    const StereoCalibration& c = backend.camera().calibration();
    for (int v = 0; v < r.labels.rows; v += 4) {
      for (int u = 0; u < r.labels.cols; u += 4) {
        if (r.labels.at<uchar>(v, u) != SimBackend::kLabelObject) continue;
        const double Z = r.depth.at<float>(v, u);
        const Eigen::Vector3d p_C((u - c.cx()) / c.fx() * Z, (v - c.cy()) / c.fy() * Z, Z);
        if ((X_OC * p_C).x() > 0.149) ++distinct_pixels;
      }
    }
  }
  EXPECT_EQ(visible_frames, 0);
  EXPECT_EQ(distinct_pixels, 0);
  // The robot can win: its angular speed on the ring exceeds the operator's turn rate,
  // so driving round it eventually sees the face.
  RingAction round;  // counter-clockwise most of the way round
  round.target_angle_rad = 5.0;
  round.linear_speed_mps = 0.45;
  round.turn_rate_radps = 0.45 / options.ring_radius_m;
  backend.base().Execute(round);
  bool seen = false;
  for (int i = 0; i < 15 * 40 && !seen; ++i) {
    backend.camera().Grab();
    seen = FaceInView(backend, n_O, c_O);
  }
  EXPECT_TRUE(seen);
}

TEST(SimBackend, AdversarialOperatorWithPositionWalkStillHidesTheFace) {
  SimOptions options = Box4Options(3);
  options.operator_policy.kind = OperatorKind::kAdversarial;
  options.operator_policy.adversarial_position_walk = true;
  options.operator_policy.walk_speed_sigma_mps = 0.05;
  options.base_yaw_rad = kPi;  // face already turned away from the robot on +x
  SimBackend backend(options);
  const Eigen::Vector3d n_O(1, 0, 0), c_O(0.15, 0, 0.2);
  double moved = 0.0;
  int visible = 0;
  for (int i = 0; i < 120; ++i) {  // 60 s
    backend.Advance(0.5);
    moved = std::max(moved, backend.TrueX_WT().translation().head<2>().norm());
    if (FaceInView(backend, n_O, c_O)) ++visible;
  }
  EXPECT_GT(moved, 0.03);
  EXPECT_EQ(visible, 0);
}

SimOptions ModelSetOptions(const std::string& set, int model) {
  SimOptions options;
  options.model_set = experiments::LoadModelSet(
      (std::filesystem::path(NBV_SOURCE_DIR) / "assets/models" / set / "models.yaml").string());
  options.true_model_index = model;
  return options;
}

// varied4's distinguishing face is -y, not box4's +x: the operator hides that one.
TEST(SimBackend, AdversarialOperatorHidesTheDistinguishingFaceOnAnySide) {
  SimOptions options = ModelSetOptions("varied4", 1);
  options.operator_policy.kind = OperatorKind::kAdversarial;
  options.robot_start_angle_rad = 0.0;  // robot on +x
  options.base_yaw_rad = kPi / 2 + 1.4;  // -y face of O 80 degrees off the line of sight
  SimBackend backend(options);
  const Eigen::Vector3d n_O(0, -1, 0), c_O(0, -0.12, 0.15);
  ASSERT_EQ(*options.model_set.models[1].distinguishing_normal_O, n_O);
  EXPECT_TRUE(FaceInView(backend, n_O, c_O));
  backend.Advance((kPi / 2) / options.operator_policy.max_turn_rate_radps);
  // Aimed straight away, the face opposite it (+y) looks at the robot (an operator turning
  // box4's +x away would show the robot -x instead).
  int visible = 0, opposite_visible = 0;
  for (int i = 0; i < 50; ++i) {  // 10 s
    backend.Advance(0.2);
    if (FaceInView(backend, n_O, c_O)) ++visible;
    if (FaceInView(backend, -n_O, -c_O + Eigen::Vector3d(0, 0, 0.3))) ++opposite_visible;
  }
  EXPECT_EQ(visible, 0);
  EXPECT_EQ(opposite_visible, 50);
}

// pairs4 has no distinguishing face (two faces together name a model): the adversarial
// operator has nothing to hide and holds the object still while the robot drives round.
TEST(SimBackend, AdversarialOperatorWithoutADistinguishingFaceHoldsStill) {
  SimOptions options = ModelSetOptions("pairs4", 2);
  ASSERT_FALSE(options.model_set.models[2].distinguishing_normal_O.has_value());
  options.operator_policy.kind = OperatorKind::kAdversarial;
  SimBackend backend(options);
  const Eigen::Isometry3d start = backend.TrueX_WT();
  backend.base().Execute(MakeRingAction(0.0, 2.0, 0.3, options.ring_radius_m));
  backend.Advance(10.0);
  EXPECT_GT(backend.base().GetOdometry().ring_angle_rad, 1.0);  // the robot did move
  EXPECT_TRUE(backend.TrueX_WT().isApprox(start, 1e-12));
}

TEST(SimBackend, AdversarialTurnRateMustStayBelowTheRobotsAngularSpeed) {
  SimOptions options = Box4Options();
  options.operator_policy.kind = OperatorKind::kAdversarial;
  options.operator_policy.max_turn_rate_radps = 0.6;  // robot: 0.5 m/s / 1 m = 0.5 rad/s
  try {
    SimBackend backend(options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_turn_rate_radps"), std::string::npos) << e.what();
  }
}

TEST(SimBackend, RandomWalkOperatorMovesButStaysInsideItsDisc) {
  SimOptions options = Box4Options();
  options.operator_policy.kind = OperatorKind::kRandomWalk;
  options.operator_policy.walk_speed_sigma_mps = 0.05;
  options.operator_policy.max_offset_m = 0.12;
  SimBackend backend(options);
  double max_offset = 0.0, yaw_change = 0.0;
  const Eigen::Isometry3d X_WT0 = backend.TrueX_WT();
  for (int i = 0; i < 240; ++i) {  // 120 s
    backend.Advance(0.5);
    const Eigen::Isometry3d X_WT = backend.TrueX_WT();
    max_offset = std::max(max_offset, X_WT.translation().head<2>().norm());
    yaw_change = std::max(yaw_change,
                          Eigen::AngleAxisd(X_WT0.linear().transpose() * X_WT.linear()).angle());
    EXPECT_NEAR(X_WT.translation().z(), options.base_height_m, 1e-12);
  }
  std::cout << "random walk: largest offset " << max_offset << " m (bound 0.12 m)\n";
  EXPECT_GT(max_offset, 0.06);
  EXPECT_LE(max_offset, 0.12 + 1e-9);
  EXPECT_GT(yaw_change, 0.1);
}

TEST(SimBackend, StaticOperatorNeverMovesTheObject) {
  SimOptions options = Box4Options();
  options.base_yaw_rad = 0.3;
  SimBackend backend(options);
  const Eigen::Isometry3d X_WO0 = *backend.TrueX_WO();
  EXPECT_TRUE(X_WO0.isApprox(options.InitialX_WO(), 1e-12));
  backend.base().Execute(MakeRingAction(0.0, 1.0, 0.3, options.ring_radius_m));
  backend.Advance(10.0);
  EXPECT_TRUE(backend.TrueX_WO()->isApprox(X_WO0, 1e-12));
}

TEST(SimBackend, ScriptedOperatorFollowsWaypoints) {
  const auto path = std::filesystem::temp_directory_path() / "nbv_waypoints.txt";
  std::ofstream(path) << "# t x y yaw\n0 0 0 0\n2 0.1 0 0.5\n4 0.1 0.1 0.5\n";
  SimOptions options = Box4Options();
  options.operator_policy.kind = OperatorKind::kScripted;
  options.operator_policy.waypoints_path = path.string();
  SimBackend backend(options);
  backend.Advance(1.0);
  Eigen::Isometry3d X_WT = backend.TrueX_WT();
  EXPECT_NEAR(X_WT.translation().x(), 0.05, 1e-6);
  EXPECT_NEAR(std::atan2(X_WT.linear()(1, 0), X_WT.linear()(0, 0)), 0.25, 1e-6);
  backend.Advance(4.0);
  X_WT = backend.TrueX_WT();
  EXPECT_NEAR(X_WT.translation().y(), 0.1, 1e-9);
}

TEST(SimBackend, MalformedWaypointFileNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "nbv_bad_waypoints.txt";
  std::ofstream(path) << "0 0 0 0\n1 0.1 zero 0\n";
  SimOptions options = Box4Options();
  options.operator_policy.kind = OperatorKind::kScripted;
  options.operator_policy.waypoints_path = path.string();
  try {
    SimBackend backend(options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":2"), std::string::npos) << e.what();
  }
}

TEST(SimBackend, RobotAndTurntableCollideAsSolidBodies) {
  // The operator pushes the turntable (radius 0.25 m) to x = 0.8 m, into the robot standing
  // on the ring at (1, 0) (its inner side at x = 1 - 0.125): the robot is pushed out.
  const auto path = std::filesystem::temp_directory_path() / "nbv_push_waypoints.txt";
  std::ofstream(path) << "0 0 0 0\n3 0.8 0 0\n";
  SimOptions options = Box4Options();
  options.operator_policy.kind = OperatorKind::kScripted;
  options.operator_policy.waypoints_path = path.string();
  SimBackend backend(options);
  backend.Advance(4.0);
  const double x = backend.TrueX_WB()->translation().x();
  std::cout << "robot pushed to x = " << x << " m\n";
  EXPECT_GT(x, 0.8 + 0.25 + 0.125 - 0.02);
}

}  // namespace
}  // namespace nbv::sim
