// Unit tests of the Slurm piece of `nbv sweep` (slurm_sweep.h): the scripts it writes, the
// shell quoting they rely on (run through /bin/sh and bash), which shards a resubmission
// sends, and submission, queue checks and --collect against stand-in sbatch and squeue
// programs on PATH. The real cluster: slurm_sweep_cluster_test.cc.
#include "nbv/experiments/slurm_sweep.h"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteExecutable(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

// stdout of a /bin/sh command line.
std::string Shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  pclose(pipe);
  return out;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("nbv_slurm_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(ShellQuote, LeavesPlainWordsAndQuotesTheRestSoTheShellGivesThemBack) {
  EXPECT_EQ(ShellQuote("duration_s=10"), "duration_s=10");
  EXPECT_EQ(ShellQuote("/abs/path/nbv"), "/abs/path/nbv");
  EXPECT_EQ(ShellQuote("planner.compare=[information_gain]"), "'planner.compare=[information_gain]'");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  for (const std::string word :
       {"a b", "it's", "$HOME", "`id`", "*", "x;rm -rf y", "tab\there", "new\nline", "\"q\"",
        "planner.compare=[random, greedy]", "\\", "!"}) {
    EXPECT_EQ(Shell("printf '%s' " + ShellQuote(word)), word) << ShellQuote(word);
  }
}

TEST(ArraySpec, CompressesRunsOfTaskIds) {
  EXPECT_EQ(ArraySpec({1, 2, 3, 5}), "1-3,5");
  EXPECT_EQ(ArraySpec({4}), "4");
  EXPECT_EQ(ArraySpec({3, 1, 2}), "1-3");
  EXPECT_EQ(ArraySpec({1, 3, 5}), "1,3,5");
  EXPECT_EQ(ArraySpec({2, 2, 7, 8}), "2,7-8");
  EXPECT_EQ(ArraySpec({}), "");
}

SlurmSweepOptions Options(const fs::path& dir) {
  SlurmSweepOptions o;
  o.nbv_executable = (dir / "bin" / "nbv").string();
  o.config_path = "/configs/paper_sweep.yaml";
  o.out_dir = (dir / "sweep").string();
  o.overrides = {"planner.compare=[information_gain]", "duration_s=5", "note=it's a \"test\""};
  o.trials_per_model = 2;
  o.array_size = 3;
  return o;
}

using SlurmScript = TempDir;

TEST_F(SlurmScript, ArrayScriptHasTheSbatchLinesAndRunsShardKOfN) {
  SlurmSweepOptions o = Options(dir_);
  o.partition = "short";
  o.time_limit = "0:30:00";
  o.sbatch_args = {"--account=vision", "--mem=2G"};
  o.jobs_per_task = 2;
  const std::string s = SlurmArrayScript(o, "1-3");
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u) << s;
  for (const std::string line :
       {"#SBATCH --job-name=nbv-sweep\n", "#SBATCH --array=1-3\n", "#SBATCH --ntasks=1\n",
        "#SBATCH --cpus-per-task=2\n", "#SBATCH --partition=short\n", "#SBATCH --time=0:30:00\n",
        "#SBATCH --account=vision\n", "#SBATCH --mem=2G\n"}) {
    EXPECT_THAT(s, HasSubstr(line));
  }
  EXPECT_THAT(s, HasSubstr("#SBATCH --output=" + o.out_dir + "/slurm/%A_%a.out\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --chdir=" + o.out_dir + "\n"));
  // Every #SBATCH line comes before the first command (sbatch stops reading them there).
  EXPECT_LT(s.rfind("#SBATCH"), s.find("set -eu"));
  EXPECT_THAT(s, HasSubstr("--no-summary"));
  EXPECT_THAT(s, HasSubstr("--no-train"));
  EXPECT_THAT(s, HasSubstr(CollectCommand(o)));

  // Run as array task 2 with a stand-in nbv that prints its arguments one a line: the words
  // arrive as written, the overrides' brackets, quotes and spaces included.
  fs::create_directories(dir_ / "bin");
  WriteExecutable(o.nbv_executable, "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done\n");
  const fs::path script = dir_ / "array.sh";
  std::ofstream(script) << s;
  const std::string args = Shell("SLURM_ARRAY_TASK_ID=2 bash " + script.string());
  EXPECT_EQ(args, "sweep\n/configs/paper_sweep.yaml\n--shard\n2/3\n--out\n" + o.out_dir +
                      "\n--trials\n2\n--set\nplanner.compare=[information_gain]\n--set\n"
                      "duration_s=5\n--set\nnote=it's a \"test\"\n--jobs\n2\n--no-summary\n"
                      "--no-train\n--no-figures\n");
  // Outside an array it refuses rather than running shard "/3".
  EXPECT_EQ(Shell("bash " + script.string() + " 2>/dev/null; echo \"exit $?\""), "exit 1\n");
}

TEST_F(SlurmScript, NoPartitionOrTimeLinesUnlessAskedAndKeepFramesPassesOn) {
  SlurmSweepOptions o = Options(dir_);
  o.keep_frames = true;
  const std::string s = SlurmArrayScript(o, "2,3");
  EXPECT_THAT(s, Not(HasSubstr("--partition")));
  EXPECT_THAT(s, Not(HasSubstr("--time")));
  EXPECT_THAT(s, HasSubstr("#SBATCH --array=2,3\n"));
  EXPECT_THAT(s, HasSubstr(" --keep-frames\n"));
}

TEST_F(SlurmScript, CollectScriptDependsOnTheArrayAndRunsCollect) {
  SlurmSweepOptions o = Options(dir_);
  o.figures = false;
  o.partition = "short";
  const std::string s = SlurmCollectScript(o, "4242");
  EXPECT_THAT(s, HasSubstr("#SBATCH --dependency=afterany:4242\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --job-name=nbv-sweep-collect\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --partition=short\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --output=" + o.out_dir + "/slurm/collect_%j.out\n"));
  EXPECT_THAT(s, HasSubstr("exec " + CollectCommand(o) + "\n"));
  EXPECT_THAT(CollectCommand(o), HasSubstr(" --collect --out " + o.out_dir + " --trials 2 --set "
                                           "'planner.compare=[information_gain]' --set duration_s=5"));
  EXPECT_THAT(CollectCommand(o), HasSubstr(" --no-figures"));
}

TEST_F(SlurmScript, RejectsWhatAnSbatchLineCannotHold) {
  const auto expect_invalid = [&](SlurmSweepOptions o, const std::string& named) {
    EXPECT_THAT(test::ErrorOf<std::invalid_argument>([&] { SlurmArrayScript(o, "1"); }),
                HasSubstr(named));
  };
  SlurmSweepOptions o = Options(dir_);
  o.out_dir = "runs/sweep";
  expect_invalid(o, "absolute");
  o = Options(dir_);
  o.nbv_executable = "nbv";
  expect_invalid(o, "nbv executable");
  o = Options(dir_);
  o.out_dir = "/runs/my sweep";
  expect_invalid(o, "sweep folder");
  o = Options(dir_);
  o.out_dir = "/runs/100%";
  expect_invalid(o, "'%'");
  o = Options(dir_);
  o.partition = "a b";
  expect_invalid(o, "--partition");
  o = Options(dir_);
  o.sbatch_args = {"account=x"};
  expect_invalid(o, "--sbatch-arg");
  o = Options(dir_);
  o.array_size = 0;
  expect_invalid(o, "--array-size");
  EXPECT_THROW(SlurmArrayScript(Options(dir_), ""), std::invalid_argument);
}

// A sweep folder holding trials in every state; plan of 2 models x 3 seeds = 6 trials.
class SweepFolder : public TempDir {
 protected:
  void SetUp() override {
    TempDir::SetUp();
    out_ = (dir_ / "sweep").string();
    plan_ = PlanTrials({"a", "b"}, {"greedy"}, 3, 10);
    fs::create_directories(fs::path(out_) / "trials");
  }
  void Finish(const TrialSpec& t) {
    const fs::path d = fs::path(out_) / "trials" / t.id();
    fs::create_directories(d);
    std::ofstream(d / "summary.json")
        << "{\n  \"true_model\": \"" << t.true_model << "\",\n  \"identified_model\": \""
        << t.true_model << "\",\n  \"planner\": \"" << t.planner << "\",\n  \"seed\": " << t.seed
        << ",\n  \"decisions_to_identify\": 2,\n  \"time_to_identify_s\": 7.5,\n"
        << "  \"decisions\": 3\n}\n";
    std::ofstream(d.string() + ".log") << "done\n";
  }
  void Fail(const TrialSpec& t) {
    const fs::path d = fs::path(out_) / "trials" / t.id();
    fs::create_directories(d);
    std::ofstream(d.string() + ".log") << "nbv: error: boom\n";
  }
  std::string out_;
  std::vector<TrialSpec> plan_;
};

TEST_F(SweepFolder, ProgressAndTheShardsAResubmissionSends) {
  Finish(plan_[0]);
  Finish(plan_[1]);
  Fail(plan_[2]);
  Finish(plan_[4]);
  const SweepProgress p = CheckSweepProgress(out_, plan_);
  EXPECT_EQ(p.finished, (std::vector<std::string>{plan_[0].id(), plan_[1].id(), plan_[4].id()}));
  EXPECT_EQ(p.failed, std::vector<std::string>{plan_[2].id()});
  EXPECT_EQ(p.not_run, (std::vector<std::string>{plan_[3].id(), plan_[5].id()}));
  EXPECT_EQ(p.unfinished(), 3);
  // Shard K of 3 holds trials K-1 and K+2: 1 -> {0, 3}, 2 -> {1, 4}, 3 -> {2, 5}.
  EXPECT_EQ(UnfinishedShards(out_, plan_, 3), (std::vector<int>{1, 3}));
  EXPECT_EQ(UnfinishedShards(out_, plan_, 6), (std::vector<int>{3, 4, 6}));
  EXPECT_EQ(UnfinishedShards(out_, plan_, 1), std::vector<int>{1});
  for (const TrialSpec& t : plan_) Finish(t);
  EXPECT_TRUE(UnfinishedShards(out_, plan_, 3).empty());
}

// Stand-in sbatch and squeue first on PATH: sbatch logs its arguments and a copy of the
// script and prints the next job id; squeue lists the ids in FAKE_SLURM/queued.
class FakeSlurm : public SweepFolder {
 protected:
  void SetUp() override {
    SweepFolder::SetUp();
    fake_ = dir_ / "fake";
    fs::create_directories(fake_ / "bin");
    WriteExecutable(fake_ / "bin" / "sbatch",
                    "#!/bin/sh\n"
                    "d=" + fake_.string() + "\n"
                    "if [ -f $d/fail ]; then cat $d/fail >&2; exit 1; fi\n"
                    "n=$(cat $d/next 2>/dev/null || echo 100); echo $((n + 1)) > $d/next\n"
                    "echo \"$*\" >> $d/sbatch.log; cp \"$2\" $d/script_$n.sh\n"
                    "echo \"$n;testcluster\"\n");
    WriteExecutable(fake_ / "bin" / "squeue",
                    "#!/bin/sh\n"
                    "d=" + fake_.string() + "\n"
                    "grep -qx \"$3\" $d/queued 2>/dev/null && echo \"$3\"\n"
                    "exit 0\n");
    old_path_ = std::getenv("PATH");
    setenv("PATH", ((fake_ / "bin").string() + ":" + old_path_).c_str(), 1);
    options_ = Options(dir_);
    options_.out_dir = out_;
    options_.trials_per_model = 3;
    options_.array_size = 3;
    options_.figures = false;
  }
  void TearDown() override {
    setenv("PATH", old_path_.c_str(), 1);
    SweepFolder::TearDown();
  }
  fs::path fake_;
  std::string old_path_;
  SlurmSweepOptions options_;
};

TEST_F(FakeSlurm, SubmitsOnlyTheUnfinishedShardsThenACollectJobAfterThem) {
  Finish(plan_[0]);
  Finish(plan_[1]);
  Finish(plan_[4]);
  const SlurmSubmission s = SubmitSlurmSweep(options_, plan_, true);
  EXPECT_EQ(s.array_job_id, "100");
  EXPECT_EQ(s.collect_job_id, "101");
  EXPECT_EQ(s.tasks, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.trials, 6);
  EXPECT_EQ(s.finished_before, 3);
  EXPECT_EQ(ReadFile(fake_ / "sbatch.log"), "--parsable " + out_ + "/slurm/array.sh\n"
                                            "--parsable " + out_ + "/slurm/collect.sh\n");
  EXPECT_THAT(ReadFile(fake_ / "script_100.sh"), HasSubstr("#SBATCH --array=1,3\n"));
  EXPECT_THAT(ReadFile(fake_ / "script_101.sh"), HasSubstr("#SBATCH --dependency=afterany:100\n"));
  EXPECT_EQ(ReadFile(fs::path(out_) / "slurm" / "jobs.txt"), "array 100\ncollect 101\n");
  EXPECT_THAT(ReadFile(fs::path(out_) / "slurm" / "command.txt"),
              HasSubstr(" --slurm --out " + out_ + " --trials 3 "));
  EXPECT_THAT(ReadFile(fs::path(out_) / "slurm" / "plan.txt"),
              HasSubstr("trial " + plan_[5].id() + "\n"));

  // While job 100 is queued, a resubmission would run the same trials twice: refused.
  std::ofstream(fake_ / "queued") << "100\n";
  const std::string queued =
      test::ErrorOf<std::runtime_error>([&] { SubmitSlurmSweep(options_, plan_, false); });
  EXPECT_THAT(queued, HasSubstr("job 100 of this sweep is still in the queue"));
  EXPECT_THAT(queued, HasSubstr("scancel 100"));
  fs::remove(fake_ / "queued");
  // Another plan in the same folder: refused.
  SlurmSweepOptions other = options_;
  other.overrides.push_back("duration_s=60");
  EXPECT_THROW(SubmitSlurmSweep(other, plan_, false), std::runtime_error);
  // Once every trial has finished there is nothing to submit.
  for (const TrialSpec& t : plan_) Finish(t);
  const SlurmSubmission done = SubmitSlurmSweep(options_, plan_, false);
  EXPECT_TRUE(done.array_job_id.empty());
  EXPECT_TRUE(done.tasks.empty());
  EXPECT_EQ(done.finished_before, 6);
}

TEST_F(FakeSlurm, SbatchFailureNamesTheCommandAndItsError) {
  std::ofstream(fake_ / "fail") << "sbatch: error: invalid partition specified: nope\n";
  const std::string error =
      test::ErrorOf<std::runtime_error>([] { SubmitBatchScript("/x/array.sh"); });
  EXPECT_THAT(error, HasSubstr("`sbatch --parsable /x/array.sh` failed (exit 1)"));
  EXPECT_THAT(error, HasSubstr("invalid partition specified: nope"));
}

TEST_F(FakeSlurm, MissingSbatchIsNamed) {
  setenv("PATH", (dir_ / "empty").string().c_str(), 1);
  const std::string error =
      test::ErrorOf<std::runtime_error>([] { SubmitBatchScript("/x/array.sh"); });
  EXPECT_THAT(error, HasSubstr("'sbatch' not found on PATH"));
  EXPECT_THAT(error, HasSubstr("slurm-client"));
}

TEST_F(FakeSlurm, JobInQueueAsSqueueSaysAndAPurgedJobIsNotQueued) {
  std::ofstream(fake_ / "queued") << "7\n";
  EXPECT_TRUE(JobInQueue("7"));
  EXPECT_FALSE(JobInQueue("8"));
  WriteExecutable(fake_ / "bin" / "squeue",
                  "#!/bin/sh\necho 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1\n");
  EXPECT_FALSE(JobInQueue("9"));
  WriteExecutable(fake_ / "bin" / "squeue",
                  "#!/bin/sh\necho 'slurm_load_jobs error: Unable to contact slurm controller' >&2\n"
                  "exit 1\n");
  EXPECT_THROW(JobInQueue("9"), std::runtime_error);
}

TEST_F(FakeSlurm, CollectMergesTheFinishedAndNamesTheRestWithTheResubmission) {
  SubmitSlurmSweep(options_, plan_, false);
  Finish(plan_[0]);
  Finish(plan_[1]);
  Fail(plan_[2]);
  Finish(plan_[3]);
  std::ofstream(fake_ / "queued") << "100\n";
  const CollectResult r = CollectSweep(out_, plan_, false, "unused hint");
  EXPECT_EQ(r.progress.finished.size(), 3u);
  EXPECT_EQ(r.progress.unfinished(), 3);
  EXPECT_TRUE(r.figures.empty());
  EXPECT_THAT(r.report, HasSubstr("| greedy | 3 | 3/3 (100%) |"));
  EXPECT_THAT(r.report, HasSubstr("3 of 6 trials finished"));
  EXPECT_THAT(r.report, HasSubstr(out_ + "/trials/" + plan_[2].id() + ".log"));
  EXPECT_THAT(r.report, HasSubstr("    " + plan_[4].id() + "\n"));
  EXPECT_THAT(r.report, HasSubstr("job 100 is still in the queue"));
  EXPECT_THAT(r.report, HasSubstr(ReadFile(fs::path(out_) / "slurm" / "command.txt")));
  EXPECT_THAT(r.report, Not(HasSubstr("unused hint")));
  const std::string csv = ReadFile(fs::path(out_) / "summary.csv");
  EXPECT_THAT(csv, HasSubstr(plan_[3].id() + ",greedy,b,b,10,"));
  // Collecting with another plan than was submitted is an error, not a quiet subset.
  EXPECT_THROW(CollectSweep(out_, PlanTrials({"a", "b"}, {"greedy"}, 2, 10), false, ""),
               std::runtime_error);
}

TEST_F(SweepFolder, CollectOnASweepNeverSubmittedSuggestsTheGivenRerun) {
  Finish(plan_[0]);
  const CollectResult r = CollectSweep(out_, plan_, false, "nbv sweep again");
  EXPECT_EQ(r.progress.unfinished(), 5);
  EXPECT_THAT(r.report, HasSubstr("    nbv sweep again\n"));
  for (const TrialSpec& t : plan_) Finish(t);
  const CollectResult all = CollectSweep(out_, plan_, false, "nbv sweep again");
  EXPECT_EQ(all.progress.unfinished(), 0);
  EXPECT_THAT(all.report, HasSubstr("6 of 6 trials finished"));
  EXPECT_THAT(all.report, Not(HasSubstr("rerun")));
}

// The command line refuses option combinations that mean nothing, before loading anything.
TEST(SlurmCli, RejectsOptionsThatNeedOrExcludeSlurm) {
  const std::string sweep = std::string(NBV_EXE) + " sweep " + NBV_SOURCE_DIR +
                            "/experiments/configs/paper_sweep.yaml --out /nonexistent ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--partition short", "--partition requires --slurm"},
      {"--array-size 4", "--array-size requires --slurm"},
      {"--dependent-collect", "--dependent-collect requires --slurm"},
      {"--wait", "--wait requires --slurm"},
      {"--slurm --collect", "excludes"},
      {"--slurm --shard 1/2", "excludes"},
      {"--slurm --no-train", "excludes"},
      {"--collect --jobs 2", "excludes"},
      {"--collect --shard 2/3", "excludes"},
      {"--slurm --array-size 0", "--array-size"},
  };
  for (const auto& [args, message] : cases) {
    const std::string out = Shell(sweep + args + " 2>&1; echo \"exit $?\"");
    EXPECT_THAT(out, HasSubstr(message)) << args;
    EXPECT_THAT(out, Not(HasSubstr("exit 0"))) << args;
  }
}

}  // namespace
}  // namespace nbv::experiments
