// `nbv train` on the hardware code path, without hardware: the operator's part is a
// callback that puts the named model on the emulated turntable, Er1Base drives the ER-1
// emulator round the ring to each training view, and the BumbleBee2 path sees what the
// simulator renders from the emulated robot's true pose. The views are registered with
// wheel odometry only, as on the robot.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "emulated_rig.h"
#include "nbv/core/training.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/sim/sim_backend.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;

experiments::ExperimentConfig TwoBoxConfig(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"backend=hw", "training.views=8",
                                        "hw.training.speed_mps=0.4",
                                        "hw.training.settle_frames=1"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  experiments::ExperimentConfig c = experiments::LoadExperimentConfig(
      std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml", overrides);
  c.model_set.models.resize(2);
  for (ModelSpec& m : c.model_set.models) m.prior = 0.5;
  return c;
}

// The rig with both boxes on the turntable, only the one the operator placed visible.
struct TwoBoxRig {
  explicit TwoBoxRig(const experiments::ExperimentConfig& c)
      : rig(c.ring_radius_m, 0.0, [&](sim::StereoRenderer& r) {
          r.AddInstance(r.AddGroundPlane(4.0, 0.5, {0.55, 0.55, 0.5}, {0.4, 0.4, 0.38}),
                        Eigen::Isometry3d::Identity(), 4);
          const double h = c.hw_training.object_height_m;
          r.AddInstance(r.AddCylinder(c.sim.base_radius_m, h, {0.2, 0.2, 0.22}),
                        Eigen::Isometry3d::Identity(), 2);
          Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
          X_WO.translation().z() = h;
          for (const ModelSpec& m : c.model_set.models) {
            boxes.push_back(r.AddInstance(r.AddMesh(m.mesh_path), X_WO, 1));
            r.SetInstanceVisible(boxes.back(), false);
          }
        }) {}

  // The operator: shows the model the instruction names.
  OperatorPrompt Operator(const experiments::ExperimentConfig& c) {
    return [this, &c](const std::string& instruction) {
      instructions.push_back(instruction);
      for (size_t i = 0; i < boxes.size(); ++i) {
        const bool named =
            instruction.find("'" + c.model_set.models[i].name + "'") != std::string::npos;
        rig.renderer->SetInstanceVisible(boxes[i], named);
      }
    };
  }

  std::vector<int> boxes;  // filled while `rig` is constructed
  test::EmulatedRig rig;
  std::vector<std::string> instructions;
};

TEST(RingTraining, TheRobotDrivesToTheViewsAndLearnsWhatTheSimulatorLearnsFromExactViews) {
  const experiments::ExperimentConfig c = TwoBoxConfig();
  TwoBoxRig rig(c);
  const std::string out = (fs::path(NBV_BINARY_DIR) / "test_output" / "ring_training.nbvdb").string();
  fs::remove(out);
  const ModelDatabase hw_db =
      experiments::TrainDatabaseOnRing(c, out, false, *rig.rig.backend, rig.Operator(c));
  ASSERT_TRUE(fs::exists(out));
  ASSERT_EQ(rig.instructions.size(), 2u);
  EXPECT_NE(rig.instructions[0].find("'box1'"), std::string::npos) << rig.instructions[0];
  EXPECT_NE(rig.instructions[1].find("'box2'"), std::string::npos) << rig.instructions[1];
  EXPECT_TRUE(rig.rig.backend->base().IsIdle());
  // The same views, taken exactly where asked, in simulation.
  sim::SimOptions clean = c.sim;
  clean.pixel_noise_sigma = 0.0;
  const std::unique_ptr<TrainingStage> exact = sim::MakeSimTrainingStage(clean);
  const ModelDatabase sim_db =
      TrainModelDatabase(c.model_set, *exact, experiments::RingTrainingOptions(c));
  ASSERT_EQ(hw_db.num_models(), 2);
  for (int m = 0; m < 2; ++m) {
    const ModelEntry& a = hw_db.model(m);
    const ModelEntry& b = sim_db.model(m);
    ASSERT_GT(a.num_features(), 150) << a.name;
    // Registered by odometry, the hardware-trained features lie where the exact views put
    // the features that look the same (the BumbleBee2 path's debayering and downsampling
    // change which SIFT features appear, not where a feature is).
    std::vector<double> offsets;
    for (int i = 0; i < a.num_features(); ++i) {
      double nearest = 1e9;
      for (int j = 0; j < b.num_features(); ++j) {
        const double d = (a.points_O[i] - b.points_O[j]).norm();
        if (d < 0.03 && d < nearest &&
            cv::norm(a.descriptors.row(i), b.descriptors.row(j), cv::NORM_L2) < 200.0) {
          nearest = d;
        }
      }
      if (nearest < 1e9) offsets.push_back(nearest);
    }
    ASSERT_GT(offsets.size(), static_cast<size_t>(a.num_features() / 4))
        << a.name << ": " << offsets.size() << " of " << a.num_features()
        << " features also in the exact-view database (" << b.num_features() << ")";
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    const double median = offsets[offsets.size() / 2];
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() * 9 / 10, offsets.end());
    const double p90 = offsets[offsets.size() * 9 / 10];
    std::cout << a.name << ": " << offsets.size() << " of " << a.num_features()
              << " features found in the exact-view database; offset median " << median * 1e3
              << " mm, 90th percentile " << p90 * 1e3 << " mm\n";
    EXPECT_LT(median, 0.004) << a.name;
    EXPECT_LT(p90, 0.012) << a.name;
  }
  EXPECT_EQ(hw_db.model_set_fingerprint(),
            c.model_set.Fingerprint() + "/" + TrainingFingerprint(experiments::RingTrainingOptions(c)));
}

TEST(RingTraining, ViewsTheRingCannotReachAreRefusedBeforeTheOperatorIsAsked) {
  const experiments::ExperimentConfig c = TwoBoxConfig({"training.distances_m=[0.85, 1.0]"});
  TwoBoxRig rig(c);
  const std::string out = (fs::path(NBV_BINARY_DIR) / "test_output" / "ring_training_bad.nbvdb").string();
  try {
    experiments::TrainDatabaseOnRing(c, out, false, *rig.rig.backend, rig.Operator(c));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("training.distances_m: [1.000]"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(rig.instructions.empty());
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace nbv
