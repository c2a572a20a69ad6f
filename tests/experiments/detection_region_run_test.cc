// Integration: the agent's detection region (planner.roi) on paper_box4 in-process (real
// Bullet world, OSMesa rendering, SIFT, the trained database). The region must contain the
// true object's projection whenever it is used, and a kidnapped object (moved and turned
// 0.9 rad between two frames) must be found again with the region on: by the region pass
// when it lands inside the region, by the full-frame retry when it does not, and by the
// next scheduled full-frame pass when retries are off.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/core/agent.h"
#include "nbv/core/pose_algebra.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/sim/sim_backend.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

ExperimentConfig PaperConfig(const std::vector<std::string>& sets) {
  std::vector<std::string> overrides = {
      "database=" + std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb"};
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  return LoadExperimentConfig(std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml",
                              overrides);
}

// The agent on the config's simulator, stepped by the test.
struct Rig {
  explicit Rig(const ExperimentConfig& c)
      : config(c),
        database(PrepareDatabase(c, false)),
        backend(c.sim),
        planner(MakePlanner(c, database, backend.X_BC())),
        extractor(c.training.features),
        agent(backend, extractor, database, c.planner.tracker, *planner, [&c] {
          AgentOptions o;
          o.duration_s = c.duration_s;
          o.settle_frames = c.planner.settle_frames;
          o.roi = c.planner.roi;
          return o;
        }()) {}
  ExperimentConfig config;
  ModelDatabase database;
  sim::SimBackend backend;
  std::unique_ptr<ActionPlanner> planner;
  StereoFeatureExtractor extractor;
  Agent agent;
};

// The 8 corners of the true model's box (ModelSpec::size_m; O at its bottom face's centre).
std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c) {
    corners.emplace_back((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(),
                         (c & 4 ? 1.0 : 0.0) * size.z());
  }
  return corners;
}

TEST(DetectionRegionRun, RegionContainsTheTrueObjectsProjection) {
  Rig rig(PaperConfig({"duration_s=30", "planner.roi.enabled=true"}));
  const StereoCalibration& calib = rig.backend.camera().calibration();
  const cv::Rect image(cv::Point(0, 0), calib.size);
  const ModelSpec& truth = rig.config.model_set.models.at(rig.config.true_model);
  int region_frames = 0;
  double area_fraction = 0.0;
  while (rig.agent.Step(nullptr)) {
    const auto& region = rig.agent.last_region();
    if (!region) continue;
    ++region_frames;
    area_fraction += region->left.area() / static_cast<double>(image.area());
    // The object's true corners in the true left camera (the agent planned with odometry).
    const Eigen::Isometry3d X_CO = rig.backend.TrueX_WC().inverse() * *rig.backend.TrueX_WO();
    double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
    double ur_min = INFINITY;
    for (const Eigen::Vector3d& p_O : BoxCorners(truth.size_m)) {
      const Eigen::Vector3d p = X_CO * p_O;
      ASSERT_GT(p.z(), 0.1);
      const double u = calib.fx() * p.x() / p.z() + calib.cx();
      const double v = calib.fy() * p.y() / p.z() + calib.cy();
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
      ur_min = std::min(ur_min, u - calib.fx() * calib.baseline_m / p.z());
    }
    const cv::Rect left = cv::Rect(cv::Point(static_cast<int>(std::floor(u_min)), static_cast<int>(std::floor(v_min))),
                                   cv::Point(static_cast<int>(std::ceil(u_max)), static_cast<int>(std::ceil(v_max)))) & image;
    const cv::Rect right = cv::Rect(cv::Point(static_cast<int>(std::floor(ur_min)), left.y),
                                    cv::Point(left.br().x, left.br().y)) & image;
    EXPECT_EQ(left & region->left, left)
        << "frame " << rig.agent.frames() << ": the true box projects to " << left
        << ", outside the left region " << region->left;
    EXPECT_EQ(right & region->right, right)
        << "frame " << rig.agent.frames() << ": the true box projects to " << right
        << " in the right image, outside the right region " << region->right;
  }
  // 150 frames, a full-frame pass every 10th: most frames use the region.
  EXPECT_GT(region_frames, 100);
  RecordProperty("region_frames", region_frames);
  RecordProperty("mean_region_area_fraction", std::to_string(area_fraction / std::max(1, region_frames)));
}

// The true model's pose error against the odometry reference (frames.csv's reference_X_WO).
struct PoseError {
  double position_m = 0.0, angle_rad = 0.0;
};
PoseError TrueModelError(Rig& rig) {
  const int true_model = rig.config.true_model;
  const ModelEstimate e = rig.agent.tracker().Estimate(true_model);
  const Odometry odometry = rig.backend.base().GetOdometry();
  const Eigen::Isometry3d X_WC_true = rig.backend.TrueX_WC();
  const Eigen::Isometry3d X_WC_odometry = odometry.X_WB * rig.backend.X_BC();
  const Eigen::Isometry3d reference = X_WC_odometry * X_WC_true.inverse() * *rig.backend.TrueX_WO();
  if (!e.initialized) return {INFINITY, INFINITY};
  const Vector6d d = PoseMinus(e.mean_X_WO.ToIsometry(), reference);
  return {d.head<3>().norm(), d.tail<3>().norm()};
}

// What a kidnap run saw: the true model's pose error just before the kidnap, on the first
// frame after it and at the end, and how the agent detected.
struct KidnapRun {
  PoseError before, after, end;
  bool after_in_region = false;  // the first frame after the kidnap was a region pass
  int retries = 0, region_frames = 0, reinitializations = 0;
};

// The operator holds the box still, then moves its base to (dx, dy) and turns it 0.9 rad
// within one frame at 10.4 s (a scripted waypoint jump); the run goes on to 20 s. The first
// frame after it (10.6 s, frame 52) is one the region is used for (a full-frame pass every
// 10th: frames 50 and 60). The robot is then at (-0.82, 0.55) looking at the origin, so
// (0.12, -0.10) keeps the box inside the predicted region and (0.30, 0.40), 0.5 m to the
// side, takes it out.
KidnapRun RunKidnap(double dx, double dy, const std::vector<std::string>& sets) {
  const fs::path dir = fs::path(NBV_BINARY_DIR) / "test_runs" / "detection_region_kidnap";
  fs::create_directories(dir);
  const fs::path waypoints = dir / "kidnap.txt";
  {
    std::ofstream out(waypoints);
    out << "0 0 0 3.14159\n10.4 0 0 3.14159\n10.45 " << dx << " " << dy << " 2.24159\n";
  }
  std::vector<std::string> all = {"duration_s=20", "sim.operator.policy=scripted",
                                  "sim.operator.waypoints=" + waypoints.string()};
  all.insert(all.end(), sets.begin(), sets.end());
  Rig rig(PaperConfig(all));
  KidnapRun r;
  Eigen::Isometry3d X_WO_before = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO_after = Eigen::Isometry3d::Identity();
  while (rig.agent.Step(nullptr)) {
    const double t = rig.backend.clock().Now();
    if (std::abs(t - 10.4) < 1e-6) {
      r.before = TrueModelError(rig);
      X_WO_before = *rig.backend.TrueX_WO();
    }
    if (std::abs(t - 10.6) < 1e-6) {
      r.after = TrueModelError(rig);
      X_WO_after = *rig.backend.TrueX_WO();
      r.after_in_region = rig.agent.last_region().has_value();
    }
  }
  r.end = TrueModelError(rig);
  r.retries = rig.agent.full_frame_retries();
  r.region_frames = rig.agent.region_frames();
  r.reinitializations = rig.agent.tracker().num_shared_reinitializations();
  const Vector6d jump = PoseMinus(X_WO_after, X_WO_before);
  EXPECT_GT(jump.head<3>().norm(), 0.15) << "the kidnap moved the object";
  EXPECT_GT(jump.tail<3>().norm(), 0.85) << "the kidnap turned the object";
  EXPECT_LT(r.before.position_m, 0.02) << "tracked before the kidnap";
  EXPECT_GE(r.reinitializations, 1) << "the belief lost the object";
  // Found again: within 2 cm and 0.1 rad at the end (10 s after the kidnap).
  EXPECT_LT(r.end.position_m, 0.02) << "position error (m) at the end";
  EXPECT_LT(r.end.angle_rad, 0.1) << "orientation error (rad) at the end";
  std::cerr << "kidnap to (" << dx << ", " << dy << "): error before " << r.before.position_m
            << " m, first frame after " << r.after.position_m << " m (region pass: "
            << r.after_in_region << "), end " << r.end.position_m << " m, " << r.end.angle_rad
            << " rad; region frames " << r.region_frames << ", retries " << r.retries
            << ", reinitialisations " << r.reinitializations << "\n";
  return r;
}

TEST(DetectionRegionRun, KidnapWithFullFramesIsFoundAtOnce) {
  const KidnapRun r = RunKidnap(0.30, 0.40, {"planner.roi.enabled=false"});
  EXPECT_EQ(r.region_frames, 0);
  EXPECT_LT(r.after.position_m, 0.02) << "found on the first frame after the kidnap";
}

TEST(DetectionRegionRun, KidnapInsideTheRegionIsFoundByTheRegionPass) {
  const KidnapRun r = RunKidnap(0.12, -0.10, {"planner.roi.enabled=true"});
  EXPECT_TRUE(r.after_in_region) << "the first frame after the kidnap was a region pass";
  EXPECT_LT(r.after.position_m, 0.02) << "found on the first frame after the kidnap";
  EXPECT_GT(r.region_frames, 80);
}

TEST(DetectionRegionRun, KidnapOutOfTheRegionIsFoundByTheFullFrameRetry) {
  const KidnapRun r = RunKidnap(0.30, 0.40, {"planner.roi.enabled=true"});
  EXPECT_FALSE(r.after_in_region) << "the region pass found too few matches";
  EXPECT_GE(r.retries, 1);
  EXPECT_LT(r.after.position_m, 0.02) << "found on the first frame after the kidnap";
}

TEST(DetectionRegionRun, KidnapOutOfTheRegionIsFoundByTheNextFullFramePassWithoutRetries) {
  const KidnapRun r =
      RunKidnap(0.30, 0.40, {"planner.roi.enabled=true", "planner.roi.min_matches=0"});
  EXPECT_EQ(r.retries, 0);
  EXPECT_TRUE(r.after_in_region);
  EXPECT_GT(r.after.position_m, 0.05) << "the region pass alone does not see the moved object";
}

}  // namespace
}  // namespace nbv::experiments
