#include "nbv/experiments/experiment_config.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.h"
#include "nbv/core/training.h"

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
    return test::ErrorOf<std::runtime_error>([&] { LoadExperimentConfig(Write(body), overrides); });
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

TEST_F(ExperimentConfigTest, DetectionRegionKeysReachThePlannerConfig) {
  const ExperimentConfig off = LoadExperimentConfig(Write("true_model: a\n"));
  EXPECT_FALSE(off.planner.roi.enabled) << "off by default";
  const ExperimentConfig c = LoadExperimentConfig(
      Write("true_model: a\nplanner: {roi: {enabled: true, full_frame_every: 5}}\n"),
      {"planner.roi.margin_px=8"});
  EXPECT_TRUE(c.planner.roi.enabled);
  EXPECT_EQ(c.planner.roi.full_frame_every, 5);
  EXPECT_DOUBLE_EQ(c.planner.roi.margin_px, 8.0);
  const std::string e = Error("true_model: a\n", {"planner.roi.full_frame_every=0"});
  EXPECT_NE(e.find("planner.roi.full_frame_every"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 1000000]"), std::string::npos) << e;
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
  EXPECT_DOUBLE_EQ(hw.hw_training.stage.speed_mps, 0.2);
  EXPECT_EQ(hw.hw_training.stage.settle_frames, 5);
  EXPECT_DOUBLE_EQ(hw.hw_training.stage.ring_radius_m, hw.ring_radius_m);
  EXPECT_EQ(hw.hw_training.stage.model_names.size(), hw.model_set.models.size());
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

// The shipped paper config resolves to the values the paper's run used (the loader reads
// every section through the structs' Serialize; before, each key was read by hand).
TEST(ExperimentConfigPaper, PaperBox4ResolvesToThePaperRun) {
  const ExperimentConfig c =
      LoadExperimentConfig(std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml");
  EXPECT_EQ(c.model_set.models[c.true_model].name, "box2");
  EXPECT_EQ(c.planner.ring.num_positions, 36);
  EXPECT_DOUBLE_EQ(c.planner.ring.speed_mps, 0.25);
  EXPECT_EQ(c.planner.nbv.num_samples, 100);
  EXPECT_EQ(c.planner.nbv.mode, NextBestViewPlannerOptions::Mode::kFast);
  EXPECT_EQ(c.planner.tracker.filter.num_particles, 500);
  EXPECT_EQ(c.planner.tracker.matcher.method, ModelMatcherOptions::Method::kBestBinFirst);
  EXPECT_EQ(c.sim.operator_policy.kind, sim::OperatorKind::kAdversarial);
  EXPECT_DOUBLE_EQ(c.sim.operator_policy.max_turn_rate_radps, 0.15);
  EXPECT_DOUBLE_EQ(c.sim.base_yaw_rad, 3.14159);
  EXPECT_DOUBLE_EQ(c.sim.camera_rate_hz, 5.0);
  EXPECT_EQ(c.training.num_azimuths, 36);
  EXPECT_EQ(c.training.distances_m, (std::vector<double>{0.85, 1.0, 1.15}));
  ASSERT_EQ(c.training.heights_m.size(), 1u);
  EXPECT_NEAR(c.training.heights_m[0], 0.22, 1e-12);
  // The ring radius is the experiment's, and every struct that needs it has it.
  EXPECT_DOUBLE_EQ(c.sim.ring_radius_m, c.ring_radius_m);
  EXPECT_DOUBLE_EQ(c.planner.ring.ring_radius_m, c.ring_radius_m);
  EXPECT_DOUBLE_EQ(c.hw.base.follower.ring_radius_m, c.ring_radius_m);
  EXPECT_DOUBLE_EQ(c.hw.base.er1.metres_per_tick, 5.8351e-6);
}

// The resolved config written into a run directory is itself a config that loads to the
// same values: it lists every field the Serialize lists, with the value in force.
TEST_F(ExperimentConfigTest, ResolvedConfigLoadsToTheSameConfig) {
  const ExperimentConfig c = LoadExperimentConfig(Write(
      "true_model: b\nseed: 3\nplanner: {particles: 70, mode: reference}\n"
      "sim: {operator: {policy: random_walk}, object: {position: [0.05, 0.0, 0]}}\n"
      "training: {views: 12, features: {sift_sigma: 1.5}}\n"));
  const fs::path resolved = dir_ / "resolved.yaml";
  std::ofstream(resolved) << c.resolved_yaml;
  const ExperimentConfig again = LoadExperimentConfig(resolved.string());
  EXPECT_EQ(again.true_model, 1);
  EXPECT_EQ(again.planner.tracker.filter.num_particles, 70);
  EXPECT_EQ(again.planner.nbv.mode, NextBestViewPlannerOptions::Mode::kReference);
  EXPECT_DOUBLE_EQ(again.sim.base_position_W.x(), 0.05);
  EXPECT_EQ(TrainingFingerprint(again.training), TrainingFingerprint(c.training));
  // Apart from its first line (the file it was resolved from), the same text.
  auto body = [](const std::string& yaml) { return yaml.substr(yaml.find('\n')); };
  EXPECT_EQ(body(again.resolved_yaml), body(c.resolved_yaml));
}

// Every training option is a key of training: (from TrainingOptions::Serialize), and
// changes the fingerprint that decides when the database is retrained.
TEST_F(ExperimentConfigTest, EveryTrainingOptionIsAKeyAndInTheFingerprint) {
  const ExperimentConfig base = LoadExperimentConfig(Write("true_model: a\n"));
  const ExperimentConfig c = LoadExperimentConfig(
      Write("true_model: a\ntraining: {features: {min_correlation: 0.7}, "
            "view_table_grid: {num_azimuth: 18}, share_features_across_models: false}\n"));
  EXPECT_DOUBLE_EQ(c.training.features.min_correlation, 0.7);
  EXPECT_EQ(c.training.view_table_grid.num_azimuth, 18);
  EXPECT_FALSE(c.training.share_features_across_models);
  EXPECT_NE(TrainingFingerprint(c.training), TrainingFingerprint(base.training));
  std::string e = Error("true_model: a\ntraining: {features: {sift_sgima: 1}}\n");
  EXPECT_NE(e.find("training.features.sift_sgima"), std::string::npos) << e;
  // A range the struct's Serialize gives is reported at the key, with its line.
  e = Error("true_model: a\ntraining: {features: {ratio: 2}}\n");
  EXPECT_NE(e.find("training.features.ratio"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 1]"), std::string::npos) << e;
  // A check across fields its struct's Validate owns is reported at the section.
  e = Error("true_model: a\ntraining: {features: {min_disparity_px: 90}}\n");
  EXPECT_NE(e.find("key 'training'"), std::string::npos) << e;
  EXPECT_NE(e.find("max_disparity_px"), std::string::npos) << e;
}

// The flat planner keys set fields of core option structs; the range each key is read
// with is the one its struct's Serialize lists, so the loader and the struct's own
// Validate accept and refuse the same values.
TEST_F(ExperimentConfigTest, PlannerKeysTakeTheirRangeFromTheCoreStruct) {
  struct Case {
    const char* key;
    const char* too_big;
    const char* range;
    void (*set)(PlannerConfig&);
    void (*validate)(const PlannerConfig&);
  };
  const Case cases[] = {
      {"particles", "20000000", "[1, 10000000]",
       [](PlannerConfig& p) { p.tracker.filter.num_particles = 20000000; },
       [](const PlannerConfig& p) { p.tracker.Validate(); }},
      {"matcher_checks", "2000000", "[1, 1000000]",
       [](PlannerConfig& p) { p.tracker.matcher.max_checks = 2000000; },
       [](const PlannerConfig& p) { p.tracker.Validate(); }},
      {"outlier_probability", "0.995", "[0, 0.99]",
       [](PlannerConfig& p) { p.tracker.measurement.outlier_probability = 0.995; },
       [](const PlannerConfig& p) { p.tracker.Validate(); }},
      {"monte_carlo_samples", "2000000", "[1, 1000000]",
       [](PlannerConfig& p) { p.nbv.num_samples = 2000000; },
       [](const PlannerConfig& p) { p.nbv.Validate(); }},
      {"speed_mps", "0.6", "[0.01, 0.5]", [](PlannerConfig& p) { p.ring.speed_mps = 0.6; },
       [](const PlannerConfig& p) { p.ring.Validate(); }},
  };
  for (const Case& c : cases) {
    const std::string e = Error("true_model: a\n", {std::string("planner.") + c.key + "=" + c.too_big});
    EXPECT_NE(e.find(std::string("planner.") + c.key), std::string::npos) << e;
    EXPECT_NE(e.find(c.range), std::string::npos) << c.key << ": " << e;
    PlannerConfig p = LoadExperimentConfig(Write("true_model: a\n")).planner;
    EXPECT_NO_THROW(c.validate(p)) << c.key;
    c.set(p);
    try {
      c.validate(p);
      ADD_FAILURE() << c.key << ": Validate accepted what the loader refuses";
    } catch (const std::invalid_argument& v) {
      EXPECT_NE(std::string(v.what()).find(c.range), std::string::npos) << v.what();
    }
  }
}

// One range per field: the bounds a struct's Serialize gives are what the loader reports
// (with file, line and key) and what the struct's Validate enforces on its own.
TEST_F(ExperimentConfigTest, ARangeIsCheckedByTheLoaderAndValidateAlike) {
  const std::string e = Error("true_model: a\nsim:\n  robot: {camera_height_m: 5}\n");
  EXPECT_NE(e.find("exp.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.robot.camera_height_m"), std::string::npos) << e;
  EXPECT_NE(e.find("[0.05, 3]"), std::string::npos) << e;
  sim::SimOptions o = LoadExperimentConfig(Write("true_model: a\n")).sim;
  o.camera_height_m = 5;
  try {
    o.Validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& v) {
    EXPECT_NE(std::string(v.what()).find("camera_height_m = 5 is out of range [0.05, 3]"),
              std::string::npos)
        << v.what();
  }
}

// sim.operator lists every operator option, adversarial_position_walk included.
TEST_F(ExperimentConfigTest, OperatorKeysComeFromTheOperatorOptions) {
  const ExperimentConfig c = LoadExperimentConfig(
      Write("true_model: a\nsim: {operator: {policy: adversarial, adversarial_position_walk: true, "
            "max_offset_m: 0.1}}\n"));
  EXPECT_TRUE(c.sim.operator_policy.adversarial_position_walk);
  const std::string e = Error("true_model: a\nsim: {operator: {policy: lazy}}\n");
  EXPECT_NE(e.find("'lazy'"), std::string::npos) << e;
  EXPECT_NE(e.find("random_walk"), std::string::npos) << e;
}

}  // namespace
}  // namespace nbv::experiments
