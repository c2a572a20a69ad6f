// Integration: the first seconds of a paper_box4 trial with the random-walk operator (real
// Bullet world, OSMesa rendering, SIFT, the trained database). The MotionNoiseEstimator has
// no displacement over a full lag in the first second and little in the next few, so Eq.
// (11)'s prediction rests on its prior: with the default (generous) prior the pose belief is
// not over-confident there; with no prior (initial_motion_weight_s = 0: the floor of
// motion_sigma_per_sqrt_s until the tracked motion is averaged) it is. Measured over 12 s
// (2026-12-20, seeds 100-102): mean NEES 1.76, 1.47, 2.13 with the prior and 11.7, 16.1,
// 5.86 without.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/experiments/nees.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

struct Pooled {
  double nees_sum = 0.0;
  int frames = 0;
  double Mean() const { return nees_sum / frames; }
};

Pooled RandomWalkTrials(double prior_weight_s) {
  Pooled pooled;
  for (int seed = 100; seed <= 102; ++seed) {
    const ExperimentConfig c = LoadExperimentConfig(
        std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml",
        {"database=" + std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb", "duration_s=12",
         "seed=" + std::to_string(seed), "sim.operator.policy=random_walk",
         "planner.initial_motion_weight_s=" + std::to_string(prior_weight_s)});
    RunOptions o;
    o.out_dir = (fs::path(NBV_BINARY_DIR) / "test_runs" /
                 ("motion_prior_" + std::to_string(seed) + "_" + std::to_string(prior_weight_s)))
                    .string();
    fs::remove_all(o.out_dir);
    o.figures = false;
    o.progress = false;
    o.keep_frames = false;
    const RunSummary s = RunExperiment(c, o).summary;
    EXPECT_TRUE(s.pose_nees_mean.has_value()) << "seed " << seed << ": the true model was never tracked";
    if (!s.pose_nees_mean) continue;
    EXPECT_GT(s.pose_nees_frames, 40) << "seed " << seed;
    pooled.nees_sum += *s.pose_nees_mean * s.pose_nees_frames;
    pooled.frames += s.pose_nees_frames;
  }
  return pooled;
}

TEST(MotionPriorRun, TheBeliefIsNotOverconfidentWhileTheOperatorsMotionIsLearned) {
  const Pooled with_prior = RandomWalkTrials(MotionNoiseEstimatorOptions{}.initial_weight_s);
  const Pooled floor_only = RandomWalkTrials(0.0);
  ASSERT_GT(with_prior.frames, 0);
  ASSERT_GT(floor_only.frames, 0);
  const double band_high = MeanNeesBand(with_prior.frames).high;
  RecordProperty("mean_nees", std::to_string(with_prior.Mean()));
  RecordProperty("mean_nees_floor_only", std::to_string(floor_only.Mean()));
  EXPECT_LT(with_prior.Mean(), band_high) << "over-confident with the default prior";
  EXPECT_GT(floor_only.Mean(), MeanNeesBand(floor_only.frames).high)
      << "without the prior the first seconds should be over-confident (the test's premise)";
}

}  // namespace
}  // namespace nbv::experiments
