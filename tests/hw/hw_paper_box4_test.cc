// The paper's experiment on the hardware code path, without hardware: Er1Base drives the
// ER-1 emulator over a pty, and the BumbleBee2 path (RAW16, deinterlace, debayer,
// downsample) is fed with frames the simulator renders from the emulated robot's true
// pose. The same runner as `nbv run --backend hw`, on wall-clock time.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "emulated_rig.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;

TEST(HwPaperBox4, EmulatedRobotIdentifiesTheTrueModel) {
  const std::string config = std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml";
  const std::string database = std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb";
  ASSERT_TRUE(fs::exists(database)) << "the train_box4_database fixture makes it";
  experiments::ExperimentConfig c = experiments::LoadExperimentConfig(
      config, {"database=" + database, "duration_s=25", "backend=hw"});
  // The object as in the config: box2 on its turntable (0.10 m), turned by yaw_rad.
  const ModelSpec& box2 = c.model_set.models[c.true_model];
  const Eigen::Isometry3d X_WO = c.sim.InitialX_WO();
  test::EmulatedRig rig(c.ring_radius_m, 0.0, [&](sim::StereoRenderer& r) {
    r.AddInstance(r.AddGroundPlane(4.0, 0.5, {0.55, 0.55, 0.5}, {0.4, 0.4, 0.38}), Eigen::Isometry3d::Identity(), 4);
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.translation() = X_WO.translation() - Eigen::Vector3d(0, 0, c.sim.base_height_m);
    r.AddInstance(r.AddCylinder(c.sim.base_radius_m, c.sim.base_height_m, {0.2, 0.2, 0.22}), X_WT, 2);
    r.AddInstance(r.AddMesh(box2.mesh_path), X_WO, 1);
  });
  experiments::RunOptions options;
  options.out_dir = (fs::path(NBV_BINARY_DIR) / "test_runs" / "hw_paper_box4").string();
  fs::remove_all(options.out_dir);
  options.figures = false;
  options.progress = false;
  const experiments::RunOutcome o =
      experiments::RunExperiment(c, options, std::move(rig.backend), nullptr);
  EXPECT_EQ(o.summary.true_model, "box2");
  EXPECT_EQ(o.summary.identified_model, "box2");
  EXPECT_GE(o.summary.p_true_final, 0.95);
  EXPECT_GE(o.summary.decisions, 1);
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "summary.json"));
}

}  // namespace
}  // namespace nbv
