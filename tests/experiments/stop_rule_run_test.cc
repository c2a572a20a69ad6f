// Integration: short paper_box4 runs in-process (real Bullet world, OSMesa rendering, SIFT,
// the trained database). Timing the stages must change no record, and the stopping rule
// must end a run as the prefix of the unstopped run, with the same identification.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// 40 s of the paper's trial: box2 is first identified at 29 s (README).
constexpr double kDurationS = 40.0;

RunOutcome RunPaperTrial(const std::string& name, bool profile, const std::vector<std::string>& sets) {
  std::vector<std::string> overrides = {
      "database=" + std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb",
      "duration_s=" + std::to_string(kDurationS)};
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  const ExperimentConfig c = LoadExperimentConfig(
      std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml", overrides);
  RunOptions o;
  o.out_dir = (fs::path(NBV_BINARY_DIR) / "test_runs" / ("stop_rule_" + name)).string();
  fs::remove_all(o.out_dir);
  o.figures = false;
  o.progress = false;
  o.keep_frames = false;
  o.profile = profile;
  return RunExperiment(c, o);
}

class StopRuleRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    full_ = new RunOutcome(RunPaperTrial("full", true, {}));
  }
  static void TearDownTestSuite() {
    delete full_;
    full_ = nullptr;
  }
  static RunOutcome* full_;
};
RunOutcome* StopRuleRun::full_ = nullptr;

TEST_F(StopRuleRun, TimingChangesNoRecord) {
  const RunOutcome untimed = RunPaperTrial("untimed", false, {});
  for (const char* f : {"frames.csv", "decisions.csv"}) {
    const std::string timed_text = ReadFile(fs::path(full_->out_dir) / f);
    ASSERT_FALSE(timed_text.empty()) << f;
    EXPECT_TRUE(timed_text == ReadFile(fs::path(untimed.out_dir) / f)) << f << " differs";
  }
  EXPECT_FALSE(untimed.summary.profile.has_value());
  EXPECT_EQ(untimed.summary.ended_by, "duration");
}

// Every stage of the loop is timed, once per frame (or decision), and they add up to no
// more than the wall time.
TEST_F(StopRuleRun, TheProfileTimesEveryStage) {
  const RunSummary& s = full_->summary;
  ASSERT_TRUE(s.profile.has_value());
  const StageTimes& t = s.profile->stages;
  for (const char* per_frame :
       {"camera/physics", "camera/render", "perception", "perception/detection",
        "perception/stereo_matching", "perception/database_matching", "f1", "frame_record"}) {
    const StageTimes::Stage* stage = t.Find(per_frame);
    ASSERT_NE(stage, nullptr) << per_frame;
    EXPECT_EQ(stage->calls, s.frames) << per_frame;
    EXPECT_GT(stage->total_s(), 0.0) << per_frame;
  }
  // The camera may grab once more: a frame stamped past the duration ends the run.
  ASSERT_NE(t.Find("camera"), nullptr);
  EXPECT_GE(t.Find("camera")->calls, s.frames);
  EXPECT_LE(t.Find("camera")->calls, s.frames + 1);
  ASSERT_NE(t.Find("decisions"), nullptr);
  EXPECT_EQ(t.Find("decisions")->calls, s.decisions);
  // The decisions that evaluated E[H+] for some candidate (a finite gain in decisions.csv)
  // are timed again as a part: the first, at H = 2 bits, evaluates all 36.
  std::istringstream rows(ReadFile(fs::path(full_->out_dir) / "decisions.csv"));
  std::string line;
  std::getline(rows, line);
  ASSERT_EQ(line.rfind("decision,frame,t,planner,ring_angle,entropy_bits,candidate,target_angle,"
                       "camera_x,camera_y,camera_z,gain_bits,chosen", 0), 0u) << line;
  std::vector<char> evaluated(s.decisions, 0);
  while (std::getline(rows, line)) {
    std::vector<std::string> cells;
    std::stringstream cell(line);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 13u) << line;
    const int d = std::stoi(cells[0]);
    ASSERT_GE(d, 0);
    ASSERT_LT(d, s.decisions);
    if (cells[11] != "nan") evaluated[d] = 1;
  }
  const long long num_evaluated = std::count(evaluated.begin(), evaluated.end(), 1);
  ASSERT_GE(num_evaluated, 1);
  ASSERT_NE(t.Find("decisions/expected_entropy"), nullptr);
  EXPECT_EQ(t.Find("decisions/expected_entropy")->calls, num_evaluated);
  EXPECT_GE(t.Find("decisions")->total, t.Find("decisions/expected_entropy")->total);
  ASSERT_NE(t.Find("setup"), nullptr);
  ASSERT_NE(t.Find("records"), nullptr);
  EXPECT_LE(t.TopLevelTotalS(), s.profile->wall_s);
  EXPECT_GE(t.Find("camera")->total, t.Find("camera/render")->total);
  EXPECT_GE(t.Find("perception")->total, t.Find("perception/detection")->total);
}

TEST_F(StopRuleRun, StoppedRunIsThePrefixOfTheFullRunWithTheSameIdentification) {
  const RunOutcome stopped = RunPaperTrial("stopped", true, {"stop.rule=identified", "stop.hold_s=1"});
  const RunSummary& a = full_->summary;
  const RunSummary& b = stopped.summary;
  EXPECT_EQ(a.ended_by, "duration");
  ASSERT_EQ(b.ended_by, "identified_hold") << "box2 is identified by 29 s in the full run";
  EXPECT_EQ(b.held_model, "box2");
  EXPECT_LT(b.frames, a.frames);
  EXPECT_LT(b.simulated_duration_s, a.simulated_duration_s);
  // Held 1 s from the first identification (frames 0.2 s apart).
  ASSERT_TRUE(a.first_identified_s.has_value());
  EXPECT_GE(b.simulated_duration_s, *a.first_identified_s + 1.0 - 1e-9);
  for (const char* f : {"frames.csv", "decisions.csv"}) {
    const std::string full_text = ReadFile(fs::path(full_->out_dir) / f);
    const std::string stopped_text = ReadFile(fs::path(stopped.out_dir) / f);
    ASSERT_FALSE(stopped_text.empty()) << f;
    EXPECT_EQ(full_text.compare(0, stopped_text.size(), stopped_text), 0)
        << f << " of the stopped run is not the start of the full run's";
  }
  EXPECT_EQ(b.first_identified_model, a.first_identified_model);
  EXPECT_EQ(b.first_identified_s, a.first_identified_s);
  EXPECT_EQ(b.first_identification_correct, a.first_identification_correct);
  EXPECT_EQ(b.time_to_identify_s, a.time_to_identify_s);
  EXPECT_EQ(b.decisions_to_identify, a.decisions_to_identify);
  EXPECT_EQ(b.identified_model, "box2");
}

}  // namespace
}  // namespace nbv::experiments
