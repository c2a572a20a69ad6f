// A robot fault in the middle of a run on the hardware code path (the emulated rig of
// hw_paper_box4_test): the ER-1's USB adapter is unplugged a few seconds in and re-plugged
// 0.3 s later. The run ends with the fault's message (usually before the port is back);
// the motors must end stopped all the same (Er1Base's destructor keeps reopening the port),
// and the run directory must be finished and valid up to the fault: whole CSV rows with the header's columns, the frames up to the
// fault all there, summary.json saying ended_by "fault" and counting the rows written.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "emulated_rig.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "run_directory_check.h"
#include "wait_for.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

TEST(HwFaultRun, UnpluggedRobotEndsTheRunWithAValidRunDirectory) {
  const std::string config = std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml";
  const std::string database = std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb";
  ASSERT_TRUE(fs::exists(database)) << "the train_box4_database fixture makes it";
  experiments::ExperimentConfig c = experiments::LoadExperimentConfig(
      config, {"database=" + database, "duration_s=60", "backend=hw"});
  const Eigen::Isometry3d X_WO = c.sim.InitialX_WO();
  test::EmulatedRig rig(c.ring_radius_m, 0.0, [&](sim::StereoRenderer& r) {
    r.AddInstance(r.AddMesh(c.model_set.models[c.true_model].mesh_path), X_WO, 1);
  });
  hw::Er1Emulator& emulator = *rig.emulator;
  // The backend's clock (the CSVs' t) against steady time, so the fault has a t too.
  const double clock0 = rig.backend->clock().Now();
  const Steady::time_point steady0 = Steady::now();
  experiments::RunOptions options;
  options.out_dir = (fs::path(NBV_BINARY_DIR) / "test_runs" / "hw_fault_run").string();
  fs::remove_all(options.out_dir);
  options.figures = false;
  options.progress = false;

  // The fault 6 s into the run (a decision or two in).
  Steady::time_point injected;
  std::thread injector([&] {
    std::this_thread::sleep_for(std::chrono::seconds(6));
    injected = Steady::now();
    emulator.Disconnect(0.3);
  });
  std::string error;
  try {
    experiments::RunExperiment(c, options, std::move(rig.backend), nullptr);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  injector.join();
  const double fault_t = clock0 + std::chrono::duration<double>(injected - steady0).count();

  // Ended by the fault (at the next frame, or the next action the base refuses), naming it.
  EXPECT_NE(error.find("ER-1 on '" + emulator.port_path() + "'"), std::string::npos)
      << "the run must end with the ER-1's fault: '" << error << "'";
  EXPECT_TRUE(test::WaitFor([&] { return emulator.motors_stopped(); }, 1.0))
      << "the motors were left running after the run ended on a hang-up";
  const test::RunDirectoryCheck check = test::CheckRunDirectory(options.out_dir, "fault");
  for (const std::string& problem : check.problems) ADD_FAILURE() << problem;
  const std::string fault = check.summary.value("fault", std::string());
  EXPECT_NE(fault.find("ER-1 on '"), std::string::npos) << fault;
  EXPECT_NE(error.find(fault), std::string::npos) << "summary.json's fault is not the error";
  // Frames ran until the fault and on until the next decision found it.
  EXPECT_GE(check.frames, 2);
  // Every processed frame is written (summary.json's count, checked above); the run went
  // on to the fault: the last frame was captured at most a frame interval before it, plus
  // a decision's computing (no frame is captured meanwhile; up to ~0.7 s under load).
  EXPECT_GE(check.last_frame_t, fault_t - check.max_frame_gap_s - 1.0)
      << "frames before the fault are missing (fault at t " << fault_t << ")";
  EXPECT_LT(check.last_frame_t, 59.0) << "the run went on to its duration";
}

}  // namespace
}  // namespace nbv
