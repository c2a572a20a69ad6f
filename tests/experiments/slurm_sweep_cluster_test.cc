// Integration: `nbv sweep --slurm` on a real Slurm — the one-node cluster on localhost that
// the slurm_cluster fixture starts (slurm/start_slurm.sh: munged, slurmctld, slurmd) — with
// a small sweep of the paper's config (4 models, 1 seed, the information-gain planner, 5 s
// simulated, the distinguishing face in view) through the `nbv` executable. The merged summary must equal the one
// `nbv sweep --jobs 2` gives on the same seeds (every column but wall_time_s), and after a
// failed and a never-started trial a resubmission must rerun exactly those two.
//
// Skips (with the reason) only when the fixture could not run a cluster because this is
// not root; as root, a cluster that did not start is a failure.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "run_command.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kState = fs::path(NBV_BINARY_DIR) / "test_runs" / "slurm_cluster";
const fs::path kWork = fs::path(NBV_BINARY_DIR) / "test_runs" / "slurm_sweep";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The small sweep, as shell words. The distinguishing face starts towards the robot
// (yaw 0), so that each trial identifies its own model within the 5 s and the four rows
// differ (with the paper's yaw of pi none would see it so soon, and all four rows would be
// the same numbers).
std::string Sweep() {
  return std::string(NBV_EXE) + " sweep " + NBV_SOURCE_DIR +
         "/experiments/configs/paper_sweep.yaml --trials 1"
         " --set 'planner.compare=[information_gain]' --set duration_s=5"
         " --set sim.object.yaw_rad=0 --set database=" + NBV_BINARY_DIR + "/databases/box4.nbvdb";
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// summary.csv as rows of column -> value, wall_time_s (the one column that depends on the
// machine's load) left out.
std::vector<std::map<std::string, std::string>> Rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) {
      if (header[i] != "wall_time_s") row[header[i]] = cells[i];
    }
    rows.push_back(row);
  }
  return rows;
}

// The job id `nbv sweep --slurm` printed ("submitted array job 12: ...").
std::string ArrayJobId(const std::string& output) {
  std::smatch m;
  static const std::regex kJob(R"(submitted array job (\d+))");
  return std::regex_search(output, m, kJob) ? m[1].str() : "";
}

class SlurmSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (fs::exists(kState / "skipped")) return;
    std::ifstream env(kState / "cluster.env");
    for (std::string line; std::getline(env, line);) {
      const auto eq = line.find('=');
      if (eq != std::string::npos && line.substr(0, eq) == "SLURM_CONF") {
        // sbatch, squeue and the jobs (sbatch exports this environment) reach the cluster.
        setenv("SLURM_CONF", line.substr(eq + 1).c_str(), 1);
      }
    }
    if (std::getenv("SLURM_CONF") == nullptr) return;
    fs::remove_all(kWork);
    fs::create_directories(kWork);
    // The reference: the same trials on this machine, two at once.
    const auto start = std::chrono::steady_clock::now();
    reference_ = new test::CommandResult(
        test::RunCommand(Sweep() + " --jobs 2 --no-figures --out " + (kWork / "jobs").string()));
    std::cout << "slurm test: the --jobs 2 reference sweep took " << Seconds(start) << " s\n";
  }
  static void TearDownTestSuite() {
    delete reference_;
    reference_ = nullptr;
  }
  void SetUp() override {
    if (fs::exists(kState / "skipped")) GTEST_SKIP() << ReadFile(kState / "skipped");
    ASSERT_NE(std::getenv("SLURM_CONF"), nullptr)
        << "no cluster recorded in " << (kState / "cluster.env")
        << ": the slurm_cluster fixture (slurm_cluster_start) did not start it";
    ASSERT_NE(reference_, nullptr);
    ASSERT_EQ(reference_->exit_code, 0) << reference_->output;
    const auto rows = Rows(kWork / "jobs" / "summary.csv");
    ASSERT_EQ(rows.size(), 4u) << reference_->output;
    // The comparison means something: the trials' results differ from each other.
    std::set<std::string> identified;
    for (const auto& row : rows) identified.insert(row.at("identified_model"));
    ASSERT_GE(identified.size(), 2u) << ReadFile(kWork / "jobs" / "summary.csv");
  }
  // Waits until the cluster's queue is empty (every job of the test has ended).
  static void WaitForEmptyQueue(double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    while (true) {
      const auto q = test::RunCommand("squeue --noheader --format='%i %T %j'");
      ASSERT_EQ(q.exit_code, 0) << q.output;
      if (q.output.empty()) return;
      ASSERT_LT(Seconds(start), timeout_s) << "jobs still queued:\n" << q.output;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
  static test::CommandResult* reference_;
};
test::CommandResult* SlurmSweep::reference_ = nullptr;

TEST_F(SlurmSweep, ArrayAndDependentCollectMergeToTheSummaryOfJobs) {
  const fs::path out = kWork / "array";
  const auto start = std::chrono::steady_clock::now();
  const auto submit = test::RunCommand(Sweep() + " --slurm --array-size 2 --dependent-collect"
                                                 " --out " + out.string());
  ASSERT_EQ(submit.exit_code, 0) << submit.output;
  EXPECT_THAT(submit.output, HasSubstr("2 task(s) of 2 (--array=1-2) for the 4 unfinished of 4"));
  const std::string job = ArrayJobId(submit.output);
  ASSERT_FALSE(job.empty()) << submit.output;
  WaitForEmptyQueue(400);
  std::cout << "slurm test: array of 2 tasks and the collect job took " << Seconds(start) << " s\n";

  // Each task ran its shard: 2 trials, none found finished.
  for (const char* task : {"1", "2"}) {
    const fs::path log = out / "slurm" / (job + "_" + task + ".out");
    EXPECT_THAT(ReadFile(log), HasSubstr("2 trials in this shard, 0 already finished, 2 run, 0 failed"))
        << log;
  }
  // The collect job ran after them and merged all four, Fig. 4 included.
  std::string collect_log;
  for (const auto& e : fs::directory_iterator(out / "slurm")) {
    if (e.path().filename().string().rfind("collect_", 0) == 0) collect_log = ReadFile(e.path());
  }
  EXPECT_THAT(collect_log, HasSubstr("4 of 4 trials finished"));
  EXPECT_THAT(collect_log, HasSubstr("fig4_information_gain.png"));
  EXPECT_TRUE(fs::exists(out / "fig4_information_gain.png"));
  const auto merged = Rows(out / "summary.csv");
  EXPECT_EQ(merged, Rows(kWork / "jobs" / "summary.csv"))
      << ReadFile(out / "summary.csv") << "\nvs --jobs 2:\n"
      << ReadFile(kWork / "jobs" / "summary.csv");

  // --collect by hand gives the same, and says nothing is missing.
  fs::remove(out / "summary.csv");
  const auto collect = test::RunCommand(Sweep() + " --collect --no-figures --out " + out.string());
  EXPECT_EQ(collect.exit_code, 0) << collect.output;
  EXPECT_THAT(collect.output, HasSubstr("4 of 4 trials finished"));
  EXPECT_EQ(Rows(out / "summary.csv"), Rows(kWork / "jobs" / "summary.csv"));
}

TEST_F(SlurmSweep, AResubmissionRerunsOnlyTheFailedAndNeverStartedTrials) {
  const fs::path out = kWork / "resubmit";
  fs::create_directories(out);
  fs::copy(kWork / "jobs" / "trials", out / "trials", fs::copy_options::recursive);
  std::vector<std::string> ids;
  for (const auto& row : Rows(kWork / "jobs" / "summary.csv")) ids.push_back(row.at("trial"));
  ASSERT_EQ(ids.size(), 4u);
  // Plan order is the models' order (box1..box4); the summary's is by trial id: the same.
  const fs::path trials = out / "trials";
  fs::remove(trials / ids[1] / "summary.json");  // failed: its log stays
  fs::remove_all(trials / ids[2]);                // never started: no log either
  fs::remove(trials / (ids[2] + ".log"));

  const auto missing = test::RunCommand(Sweep() + " --collect --no-figures --out " + out.string());
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("2 of 4 trials finished"));
  EXPECT_THAT(missing.output, HasSubstr((trials / (ids[1] + ".log")).string()));
  EXPECT_THAT(missing.output, HasSubstr("    " + ids[2] + "\n"));

  const auto start = std::chrono::steady_clock::now();
  const auto rerun = test::RunCommand(Sweep() + " --slurm --array-size 4 --wait --no-figures"
                                                " --out " + out.string());
  std::cout << "slurm test: the resubmission (2 tasks) and its --wait took " << Seconds(start)
            << " s\n";
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  // Trial i is in shard i % 4 + 1: only shards 2 and 3 had work.
  EXPECT_THAT(rerun.output, HasSubstr("2 task(s) of 4 (--array=2-3) for the 2 unfinished of 4"));
  EXPECT_THAT(rerun.output, HasSubstr("4 of 4 trials finished"));
  const std::string job = ArrayJobId(rerun.output);
  for (const char* task : {"2", "3"}) {
    EXPECT_THAT(ReadFile(out / "slurm" / (job + "_" + task + ".out")),
                HasSubstr("1 trials in this shard, 0 already finished, 1 run, 0 failed"));
  }
  // The finished trials were kept as they were, wall time and all.
  for (const size_t kept : {0u, 3u}) {
    EXPECT_EQ(ReadFile(trials / ids[kept] / "summary.json"),
              ReadFile(kWork / "jobs" / "trials" / ids[kept] / "summary.json"));
  }
  EXPECT_EQ(Rows(out / "summary.csv"), Rows(kWork / "jobs" / "summary.csv"))
      << ReadFile(out / "summary.csv");
  // Now there is nothing left to submit.
  const auto again = test::RunCommand(Sweep() + " --slurm --no-figures --out " + out.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("all 4 trials"));
  EXPECT_THAT(again.output, HasSubstr("nothing to submit"));
}

}  // namespace
}  // namespace nbv
