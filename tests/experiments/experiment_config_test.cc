#include "nbv/experiments/experiment_config.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

class ExperimentConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nbv_exp_cfg_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "m");
    for (const char* n : {"a", "b"}) std::ofstream(dir_ / "m" / (std::string(n) + ".obj")) << "v 0 0 0\n";
    std::ofstream(dir_ / "m" / "set.yaml")
        << "models:\n"
           "  - {name: a, mesh: a.obj, size: [0.3, 0.3, 0.4], prior: 0.5}\n"
           "  - {name: b, mesh: b.obj, size: [0.3, 0.3, 0.4], prior: 0.5}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& body) {
    const fs::path p = dir_ / "exp.yaml";
    std::ofstream(p) << "models: m/set.yaml\n" << body;
    return p.string();
  }
  std::string Error(const std::string& body, const std::vector<std::string>& overrides = {}) {
    try {
      LoadExperimentConfig(Write(body), overrides);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(ExperimentConfigTest, DefaultsAndValuesReachTheSimOptions) {
  const ExperimentConfig c = LoadExperimentConfig(Write(
      "true_model: b\nseed: 7\nring: {radius_m: 1.2}\nplanner: {particles: 50, negative_information: false}\n"
      "sim: {operator: {policy: random_walk}, object: {position: [0.1, 0.0, 0]}}\n"));
  EXPECT_EQ(c.true_model, 1);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.planner.tracker.filter.num_particles, 50);
  EXPECT_EQ(c.planner.nbv.seed, 7u);
  EXPECT_FALSE(c.planner.tracker.measurement.negative_information);
  EXPECT_EQ(c.planner.kind, "information_gain");
  EXPECT_EQ(c.sim.seed, 7u);
  EXPECT_EQ(c.sim.true_model_index, 1);
  EXPECT_DOUBLE_EQ(c.sim.ring_radius_m, 1.2);
  EXPECT_DOUBLE_EQ(c.sim.base_position_W.x(), 0.1);
  EXPECT_EQ(c.sim.operator_policy.kind, sim::OperatorKind::kRandomWalk);
  EXPECT_EQ(c.calibration.size, cv::Size(320, 240));
  EXPECT_EQ(c.database_path, (dir_ / "m" / "set.nbvdb").string());
}

TEST_F(ExperimentConfigTest, ResolvedConfigListsDefaultsToo) {
  const ExperimentConfig c = LoadExperimentConfig(Write("true_model: a\n"));
  EXPECT_NE(c.resolved_yaml.find("monte_carlo_samples: 100"), std::string::npos) << c.resolved_yaml;
  EXPECT_NE(c.resolved_yaml.find("policy: static"), std::string::npos) << c.resolved_yaml;
}

TEST_F(ExperimentConfigTest, OverridesApplyBeforeValidation) {
  const ExperimentConfig c =
      LoadExperimentConfig(Write("true_model: a\n"), {"true_model=b", "planner.kind=random"});
  EXPECT_EQ(c.true_model, 1);
  EXPECT_EQ(c.planner.kind, "random");
  EXPECT_NE(Error("true_model: a\n", {"planner.particles=0"}).find("planner.particles"),
            std::string::npos);
}

TEST_F(ExperimentConfigTest, UnknownKeyNamesFileLineAndKey) {
  const std::string e = Error("true_model: a\nplanner:\n  particels: 10\n");
  EXPECT_NE(e.find("exp.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("planner.particels"), std::string::npos) << e;
}

TEST_F(ExperimentConfigTest, WrongTypeAndOutOfRangeAreNamed) {
  std::string e = Error("true_model: a\nduration_s: long\n");
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("'long'"), std::string::npos) << e;
  e = Error("true_model: a\nplanner: {monte_carlo_samples: 0}\n");
  EXPECT_NE(e.find("planner.monte_carlo_samples"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 1000000]"), std::string::npos) << e;
  e = Error("true_model: a\nplanner: {kind: psychic}\n");
  EXPECT_NE(e.find("'psychic'"), std::string::npos) << e;
  EXPECT_NE(e.find("information_gain"), std::string::npos) << e;
  e = Error("true_model: a\nring: {radius_m: -1}\n");
  EXPECT_NE(e.find("ring.radius_m"), std::string::npos) << e;
}

TEST_F(ExperimentConfigTest, UnknownTrueModelListsTheModels) {
  const std::string e = Error("true_model: zebra\n");
  EXPECT_NE(e.find("'zebra'"), std::string::npos) << e;
  EXPECT_NE(e.find("a, b"), std::string::npos) << e;
}

TEST_F(ExperimentConfigTest, SimulationNeedsATrueModel) {
  EXPECT_NE(Error("seed: 1\n").find("true_model"), std::string::npos);
}

TEST_F(ExperimentConfigTest, TyposInTheOtherBackendsSectionAreCaughtToo) {
  const std::string e = Error("true_model: a\nhw: {er1_prot: /dev/ttyUSB1}\n");
  EXPECT_NE(e.find("hw.er1_prot"), std::string::npos) << e;
}

TEST_F(ExperimentConfigTest, HardwareTrainingKeysAndTheirDefaults) {
  // On hardware the robot cannot leave its ring: one training distance, the ring radius.
  const ExperimentConfig hw = LoadExperimentConfig(
      Write("backend: hw\nring: {radius_m: 1.2}\nhw: {training: {speed_mps: 0.2, settle_frames: 5}}\n"));
  ASSERT_EQ(hw.training.distances_m.size(), 1u);
  EXPECT_DOUBLE_EQ(hw.training.distances_m[0], 1.2);
  EXPECT_DOUBLE_EQ(hw.hw_training.speed_mps, 0.2);
  EXPECT_EQ(hw.hw_training.settle_frames, 5);
  EXPECT_DOUBLE_EQ(hw.hw_training.object_height_m, 0.10);
  const ExperimentConfig sim = LoadExperimentConfig(Write("true_model: a\n"));
  EXPECT_EQ(sim.training.distances_m.size(), 3u);
  const std::string e = Error("backend: hw\nhw: {training: {speed_mps: 3}}\n");
  EXPECT_NE(e.find("hw.training.speed_mps"), std::string::npos) << e;
  EXPECT_NE(Error("backend: hw\nhw: {training: {sped_mps: 3}}\n").find("hw.training.sped_mps"),
            std::string::npos);
}

TEST_F(ExperimentConfigTest, BadModelSetIsReportedThroughTheConfig) {
  std::ofstream(dir_ / "m" / "set.yaml") << "models:\n  - {name: a, mesh: nope.obj, size: [1,1,1], prior: 1}\n";
  const std::string e = Error("true_model: a\n");
  EXPECT_NE(e.find("exp.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("nope.obj"), std::string::npos) << e;
}

TEST_F(ExperimentConfigTest, ScriptedOperatorNeedsWaypoints) {
  const std::string e = Error("true_model: a\nsim: {operator: {policy: scripted}}\n");
  EXPECT_NE(e.find("waypoints"), std::string::npos) << e;
}

}  // namespace
}  // namespace nbv::experiments
