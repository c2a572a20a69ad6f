#include "nbv/experiments/sweep.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

TEST(PlanTrials, CoversEveryPlannerModelAndSeedOnce) {
  const auto trials = PlanTrials({"a", "b", "c"}, {"information_gain", "random"}, 4, 10);
  ASSERT_EQ(trials.size(), 3u * 2u * 4u);
  std::set<std::string> ids;
  for (size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].index, static_cast<int>(i));
    ids.insert(trials[i].id());
  }
  EXPECT_EQ(ids.size(), trials.size());
  EXPECT_EQ(trials.front().id(), "a__information_gain__s10");
  EXPECT_EQ(trials.back().id(), "c__random__s13");
}

TEST(Shard, ShardsPartitionTheTrialsWithoutOverlap) {
  const auto trials = PlanTrials({"a", "b"}, {"x", "y", "z"}, 5, 1);
  const int n = 4;
  std::vector<int> owner(trials.size(), 0);
  for (int k = 1; k <= n; ++k) {
    const Shard s = ParseShard(std::to_string(k) + "/" + std::to_string(n));
    for (const auto& t : trials) owner[t.index] += s.Contains(t.index) ? 1 : 0;
  }
  for (int c : owner) EXPECT_EQ(c, 1);
}

TEST(Shard, BadShardTextIsRejectedWithIt) {
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0"}) {
    try {
      ParseShard(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(PlanTrials, BadInputIsRejected) {
  EXPECT_THROW(PlanTrials({}, {"x"}, 1, 0), std::invalid_argument);
  EXPECT_THROW(PlanTrials({"a"}, {}, 1, 0), std::invalid_argument);
  EXPECT_THROW(PlanTrials({"a"}, {"x"}, 0, 0), std::invalid_argument);
}

// RunSweep drives `nbv run` processes; here a stand-in executable that writes what a
// finished run writes (summary.json) and appends its trial folder to a launch log, so the
// test sees exactly which trials were launched.
class RunSweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nbv_sweep_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    runner_ = dir_ / "fake_nbv";
    std::ofstream(runner_) << "#!/bin/sh\n"
                              "# args: run CONFIG --out DIR --set true_model=M --set planner.kind=P ...\n"
                              "out=\"$4\"; model=\"${6#true_model=}\"; planner=\"${8#planner.kind=}\"\n"
                              "mkdir -p \"$out\"\n"
                              "echo \"$out\" >> \"" + (dir_ / "launched.log").string() + "\"\n"
                              "printf '{\\n  \"true_model\": \"%s\",\\n  \"identified_model\": \"%s\",\\n"
                              "  \"planner\": \"%s\",\\n  \"decisions_to_identify\": 2,\\n"
                              "  \"time_to_identify_s\": 10\\n}\\n' \"$model\" \"$model\" \"$planner\""
                              " > \"$out/summary.json\"\n";
    fs::permissions(runner_, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int Launched() const {
    std::ifstream in(dir_ / "launched.log");
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  }
  SweepOptions Options() const {
    SweepOptions o;
    o.config_path = "unused.yaml";
    o.out_dir = (dir_ / "sweep").string();
    o.nbv_executable = runner_.string();
    o.jobs = 2;
    return o;
  }
  fs::path dir_;
  fs::path runner_;
};

TEST_F(RunSweepTest, ResumedSweepSkipsFinishedTrials) {
  const auto trials = PlanTrials({"a", "b"}, {"information_gain", "random"}, 2, 1);
  SweepOptions o = Options();
  o.shard = ParseShard("1/2");
  SweepResult first = RunSweep(o, trials);
  EXPECT_EQ(first.planned, 4);
  EXPECT_EQ(first.launched, 4);
  EXPECT_EQ(first.failed, 0);
  EXPECT_EQ(Launched(), 4);

  o.shard = ParseShard("1/1");
  SweepResult resumed = RunSweep(o, trials);
  EXPECT_EQ(resumed.planned, 8);
  EXPECT_EQ(resumed.skipped, 4);
  EXPECT_EQ(resumed.launched, 4);
  EXPECT_EQ(Launched(), 8);  // nothing ran twice

  SweepResult again = RunSweep(o, trials);
  EXPECT_EQ(again.launched, 0);
  EXPECT_EQ(again.skipped, 8);
}

TEST_F(RunSweepTest, SummaryTableCountsIdentificationsPerPlanner) {
  const auto trials = PlanTrials({"a", "b"}, {"information_gain"}, 3, 1);
  RunSweep(Options(), trials);
  const std::string md = WriteSweepSummary(Options().out_dir);
  EXPECT_NE(md.find("| information_gain | 6 | 6/6 (100%) | 2.00 | 2.0 | 2.00 |"), std::string::npos)
      << md;
  // Two random trials: one identified after 4 decisions, one never (12 decisions made).
  const fs::path trials_dir = fs::path(Options().out_dir) / "trials";
  for (const auto& [name, body] : std::vector<std::pair<std::string, std::string>>{
           {"a__random__s1", "{\n  \"true_model\": \"a\",\n  \"identified_model\": \"a\",\n"
                             "  \"planner\": \"random\",\n  \"decisions_to_identify\": 4,\n"
                             "  \"time_to_identify_s\": 20,\n  \"decisions\": 9\n}"},
           {"a__random__s2", "{\n  \"true_model\": \"a\",\n  \"identified_model\": \"b\",\n"
                             "  \"planner\": \"random\",\n  \"decisions_to_identify\": null,\n"
                             "  \"time_to_identify_s\": null,\n  \"decisions\": 12\n}"}}) {
    fs::create_directories(trials_dir / name);
    std::ofstream(trials_dir / name / "summary.json") << body << "\n";
  }
  const std::string mixed = WriteSweepSummary(Options().out_dir);
  EXPECT_NE(mixed.find("| random | 2 | 1/2 (50%) | 4.00 | 4.0 | 8.00 |"), std::string::npos)
      << mixed;
  std::ifstream csv(fs::path(Options().out_dir) / "summary.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 9);  // header + 6 + 2 trials
}

TEST_F(RunSweepTest, SummaryTableReportsCalibrationPerPlanner) {
  // Three trials: first identification right, wrong, never; a wrong model at or above the
  // threshold in two (0.99, and 0.95 exactly); NEES 6 over 100 frames and 12 over 300.
  const fs::path trials_dir = fs::path(Options().out_dir) / "trials";
  const auto write = [&](const std::string& name, const std::string& first_correct,
                         const std::string& max_wrong, const std::string& nees,
                         const std::string& nees_frames) {
    fs::create_directories(trials_dir / name);
    std::ofstream(trials_dir / name / "summary.json")
        << "{\n  \"true_model\": \"a\",\n  \"identified_model\": \"a\",\n"
        << "  \"planner\": \"information_gain\",\n  \"identify_threshold\": 0.95,\n"
        << "  \"decisions_to_identify\": 3,\n  \"time_to_identify_s\": 30,\n"
        << "  \"first_identification_correct\": " << first_correct << ",\n"
        << "  \"max_wrong_probability\": " << max_wrong << ",\n"
        << "  \"pose_nees_mean\": " << nees << ",\n"
        << "  \"pose_nees_frames\": " << nees_frames << ",\n  \"decisions\": 9\n}\n";
  };
  write("a__information_gain__s1", "true", "0.3", "6", "100");
  write("a__information_gain__s2", "false", "0.99", "12", "300");
  write("a__information_gain__s3", "null", "0.95", "null", "0");
  const std::string md = WriteSweepSummary(Options().out_dir);
  // First identification correct 1/3; wrong model >= 0.95 in 2/3; mean max P(wrong)
  // (0.3 + 0.99 + 0.95) / 3 = 0.747; NEES pooled over frames (6 100 + 12 300) / 400 = 10.5
  // (not the mean of the trial means, 9); its band for 400 frames from SciPy 1.10.1:
  //   chi2.ppf(0.025, 2400) / 400 = 5.665, chi2.ppf(0.975, 2400) / 400 = 6.344.
  EXPECT_NE(md.find("| 1/3 (33%) | 2/3 | 0.747 | 10.5 | [5.665, 6.344] (400 frames) |"),
            std::string::npos)
      << md;
  std::ifstream csv(fs::path(Options().out_dir) / "summary.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",first_identified_model,first_identified_s,first_identification_correct,"
                        "max_wrong_probability,wrong_confident_s,pose_nees_mean,pose_nees_frames,"),
            std::string::npos)
      << header;
}

// summary.csv says how each trial ended; the stages of a summary's profile object are
// not read as keys of the summary ("decisions" is both a count and a stage).
TEST_F(RunSweepTest, SummaryCsvCarriesHowTrialsEndedAndSkipsTheProfile) {
  const fs::path trials_dir = fs::path(Options().out_dir) / "trials";
  const auto write = [&](const std::string& name, const std::string& ended_by) {
    fs::create_directories(trials_dir / name);
    std::ofstream(trials_dir / name / "summary.json")
        << "{\n  \"true_model\": \"a\",\n  \"identified_model\": \"a\",\n"
        << "  \"planner\": \"information_gain\",\n  \"decisions_to_identify\": 3,\n"
        << "  \"time_to_identify_s\": 30,\n  \"decisions\": 9,\n"
        << "  \"ended_by\": \"" << ended_by << "\",\n  \"profile\": {\n"
        << "    \"wall_s\": 80,\n"
        << "    \"decisions\": {\"total_s\": 9, \"calls\": 99, \"mean_ms\": 97, \"share\": 0.1}\n"
        << "  }\n}\n";
  };
  write("a__information_gain__s1", "identified_hold");
  write("a__information_gain__s2", "duration");
  const std::string md = WriteSweepSummary(Options().out_dir);
  EXPECT_NE(md.find("stopping rule"), std::string::npos) << md;
  EXPECT_NE(md.find(": 1 of 2 trials"), std::string::npos) << md;
  // The decisions of the summaries, not the profile stage of the same name.
  EXPECT_NE(md.find("| information_gain | 2 | 2/2 (100%) | 3.00 |"), std::string::npos) << md;
  std::ifstream csv(fs::path(Options().out_dir) / "summary.csv");
  std::string header, first, second;
  std::getline(csv, header);
  std::getline(csv, first);
  std::getline(csv, second);
  EXPECT_NE(header.find(",ended_by,"), std::string::npos) << header;
  EXPECT_NE(first.find(",identified_hold,"), std::string::npos) << first;
  EXPECT_NE(second.find(",duration,"), std::string::npos) << second;
  EXPECT_NE(first.find(",9,"), std::string::npos) << "decisions: " << first;
  EXPECT_EQ(first.find("{"), std::string::npos) << first;
}

TEST_F(RunSweepTest, SummariesWithoutCalibrationFieldsShowNotAvailable) {
  const auto trials = PlanTrials({"a"}, {"random"}, 1, 1);
  RunSweep(Options(), trials);  // the stand-in writes none of the calibration fields
  const std::string md = WriteSweepSummary(Options().out_dir);
  EXPECT_NE(md.find("| n/a | n/a | n/a | n/a | n/a |"), std::string::npos) << md;
}

TEST_F(RunSweepTest, FailingTrialIsCountedAndNotMarkedFinished) {
  std::ofstream(runner_) << "#!/bin/sh\nexit 3\n";
  const auto trials = PlanTrials({"a"}, {"random"}, 2, 1);
  const SweepResult r = RunSweep(Options(), trials);
  EXPECT_EQ(r.failed, 2);
  EXPECT_FALSE(fs::exists(fs::path(Options().out_dir) / "trials" / trials[0].id() / "summary.json"));
}

}  // namespace
}  // namespace nbv::experiments
