#include "nbv/experiments/stop_rule.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/experiments/experiment_config.h"

namespace nbv::experiments {
namespace {

// A frame at `t` with these model probabilities.
FrameRecord Frame(double t, const std::vector<double>& p) {
  FrameRecord f;
  f.stamp_s = t;
  for (double v : p) {
    ModelEstimateRecord m;
    m.probability = v;
    f.models.push_back(m);
  }
  return f;
}

StopRuleOptions Identified(double hold_s) {
  StopRuleOptions o;
  o.rule = StopRuleOptions::Rule::kIdentified;
  o.hold_s = hold_s;
  return o;
}

// Feeds frames every 0.2 s (5 Hz) with P(model 0) from `p0` (the rest shared by model 1);
// returns the index of the frame after which the rule was met, -1 if never.
int StopFrame(StopRule& rule, const std::vector<double>& p0) {
  for (size_t k = 0; k < p0.size(); ++k) {
    if (rule.Observe(Frame(0.2 * (k + 1), {p0[k], 1.0 - p0[k]}))) return static_cast<int>(k);
  }
  return -1;
}

TEST(StopRule, StopsWhenAModelHasHeldTheThresholdForTheHoldTime) {
  StopRule rule(Identified(1.0), 0.95);
  // Frames 2.. at 0.96: held from t = 0.6; 1 s later is frame 7 (t = 1.6).
  const std::vector<double> p0 = {0.5, 0.9, 0.96, 0.97, 0.99, 0.99, 0.99, 0.99, 0.99, 0.99};
  EXPECT_EQ(StopFrame(rule, p0), 7);
  EXPECT_TRUE(rule.met());
  EXPECT_EQ(rule.held_model(), 0);
  EXPECT_TRUE(rule.Observe(Frame(3.0, {0.1, 0.9})));  // met stays met
}

TEST(StopRule, ADropBelowTheThresholdRestartsTheHold) {
  StopRule rule(Identified(1.0), 0.95);
  // Held 0.6 s (frames 0-3), dropped at frame 4, held again from frame 5 (t = 1.2): met at
  // frame 10 (t = 2.2), not at frame 5 when 1 s after the first crossing has passed.
  const std::vector<double> p0 = {0.96, 0.96, 0.96, 0.96, 0.5, 0.96, 0.96, 0.96,
                                  0.96, 0.96, 0.96, 0.96};
  EXPECT_EQ(StopFrame(rule, p0), 10);
}

TEST(StopRule, AWrongModelThatHoldsStopsTooForTheRuleKnowsNoTruth) {
  StopRule rule(Identified(0.4), 0.95);
  EXPECT_FALSE(rule.Observe(Frame(0.2, {0.02, 0.97, 0.01})));
  EXPECT_FALSE(rule.Observe(Frame(0.4, {0.02, 0.97, 0.01})));
  EXPECT_TRUE(rule.Observe(Frame(0.6, {0.02, 0.97, 0.01})));
  EXPECT_EQ(rule.held_model(), 1);
}

TEST(StopRule, ZeroHoldStopsAtTheFirstFrameAtTheThreshold) {
  StopRule rule(Identified(0.0), 0.95);
  EXPECT_EQ(StopFrame(rule, {0.5, 0.94, 0.95, 0.99}), 2);  // 0.95 counts: P >= threshold
}

TEST(StopRule, DurationRuleNeverStops) {
  StopRule rule(StopRuleOptions{}, 0.95);
  EXPECT_EQ(StopFrame(rule, std::vector<double>(100, 1.0)), -1);
  EXPECT_FALSE(rule.met());
  EXPECT_EQ(rule.held_model(), -1);
}

TEST(StopRule, BadHoldOrThresholdIsRejectedByName) {
  try {
    StopRule(Identified(-1.0), 0.95);
    FAIL() << "a negative hold was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stop.hold_s = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StopRule(Identified(1.0), 0.0), std::invalid_argument);
}

TEST(RunEnd, NamesAsSummaryJsonWritesThem) {
  EXPECT_EQ(ToString(RunEnd::kDuration), "duration");
  EXPECT_EQ(ToString(RunEnd::kIdentifiedHold), "identified_hold");
  EXPECT_EQ(ToString(RunEnd::kInterrupted), "interrupted");
  EXPECT_EQ(ToString(RunEnd::kFault), "fault");
}

std::string ConfigPath(const std::string& name) {
  return std::string(NBV_SOURCE_DIR) + "/experiments/configs/" + name;
}

// The paper's figure run goes to its duration; the sweep stops trials that know.
TEST(StopRuleConfig, OffForThePaperRunOnForTheSweep) {
  const ExperimentConfig run = LoadExperimentConfig(ConfigPath("paper_box4.yaml"));
  EXPECT_EQ(run.stop.rule, StopRuleOptions::Rule::kDuration);
  const ExperimentConfig sweep = LoadExperimentConfig(ConfigPath("paper_sweep.yaml"));
  EXPECT_EQ(sweep.stop.rule, StopRuleOptions::Rule::kIdentified);
  EXPECT_GT(sweep.stop.hold_s, 0.0);
  // The resolved config (config.yaml of a run) lists the keys with their values.
  EXPECT_NE(sweep.resolved_yaml.find("rule: identified"), std::string::npos) << sweep.resolved_yaml;
  EXPECT_NE(run.resolved_yaml.find("rule: duration"), std::string::npos) << run.resolved_yaml;
}

TEST(StopRuleConfig, SetOverridesAndBadValuesNameTheKey) {
  const ExperimentConfig c = LoadExperimentConfig(
      ConfigPath("paper_sweep.yaml"), {"stop.rule=duration", "stop.hold_s=2.5"});
  EXPECT_EQ(c.stop.rule, StopRuleOptions::Rule::kDuration);
  EXPECT_DOUBLE_EQ(c.stop.hold_s, 2.5);
  const auto error = [](const std::string& set) -> std::string {
    try {
      LoadExperimentConfig(ConfigPath("paper_box4.yaml"), {set});
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  std::string e = error("stop.rule=sometimes");
  EXPECT_NE(e.find("stop.rule"), std::string::npos) << e;
  EXPECT_NE(e.find("'sometimes'"), std::string::npos) << e;
  EXPECT_NE(e.find("identified"), std::string::npos) << e;
  e = error("stop.hold_s=-1");
  EXPECT_NE(e.find("stop.hold_s"), std::string::npos) << e;
  e = error("stop.hold=3");
  EXPECT_NE(e.find("stop.hold"), std::string::npos) << e;
}

}  // namespace
}  // namespace nbv::experiments
