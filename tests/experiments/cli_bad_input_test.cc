// Bad input through the `nbv` binary: signals, output paths, corrupt databases, limits.
// Each used to run on for the whole training (25 s and more) or end with a misleading
// message; each must now fail (or stop) at once and say why.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "run_command.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class NbvBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nbv_cli_bad_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  // A box4 config whose database is `database` (box1 shown).
  std::string Config(const fs::path& database, const std::string& body = "") {
    const fs::path p = dir_ / "exp.yaml";
    std::ofstream(p) << "models: " << NBV_SOURCE_DIR << "/assets/models/box4/models.yaml\n"
                     << "database: " << database.string() << "\ntrue_model: box1\n"
                     << "duration_s: 5\n" << body;
    return p.string();
  }
  // Runs `command`, timing it.
  test::CommandResult Run(const std::string& command) {
    const auto start = std::chrono::steady_clock::now();
    test::CommandResult r = test::RunCommand(command);
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  // Starts `command` in the background, waits (at most 120 s) until its output shows
  // `ready`, sends `signal`, and waits for it: the exit status, the output, and the
  // seconds from the signal to the exit in stop_seconds_.
  test::CommandResult RunAndSignal(const std::string& command, const std::string& ready,
                                   const std::string& signal) {
    const std::string log = (dir_ / "log.txt").string();
    const std::string script =
        command + " > " + log + " 2>&1 & p=$!; i=0; while [ $i -lt 1200 ] && ! grep -q '" +
        ready + "' " + log + "; do sleep 0.1; i=$((i+1)); done; kill -" + signal +
        " $p; t0=$(date +%s%N); wait $p; s=$?; t1=$(date +%s%N); cat " + log +
        "; echo; echo stop_ms=$(( (t1 - t0) / 1000000 )); exit $s";
    test::CommandResult r = test::RunCommand(script);
    const size_t at = r.output.rfind("stop_ms=");
    stop_seconds_ = at == std::string::npos ? 1e9 : std::stod(r.output.substr(at + 8)) / 1000.0;
    return r;
  }
  fs::path dir_;
  double seconds_ = 0.0;
  double stop_seconds_ = 0.0;
};

const std::string kNbv = NBV_EXE;

// SIGTERM exited 130 (as SIGINT), and only after the retraining had finished.
TEST_F(NbvBadInput, SigtermDuringTheAutomaticTrainingStopsItAndExits143) {
  const fs::path db = dir_ / "new.nbvdb";
  const auto r = RunAndSignal(kNbv + " run " + Config(db) + " --no-figures --out " +
                                  (dir_ / "run").string(),
                              "view 2/", "TERM");
  EXPECT_EQ(r.exit_code, 143) << r.output;
  EXPECT_THAT(r.output, HasSubstr("nbv run: interrupted while training the model database"));
  EXPECT_LT(stop_seconds_, 10.0) << r.output;
  EXPECT_FALSE(fs::exists(db)) << "an interrupted training saved a database";
  EXPECT_FALSE(fs::exists(dir_ / "run")) << "an interrupted training wrote a run directory";
}

// SIGINT let the retraining finish, then exited 1 with no "interrupted" line.
TEST_F(NbvBadInput, SigintDuringTheAutomaticTrainingStopsItAndExits130) {
  const auto r = RunAndSignal(kNbv + " run " + Config(dir_ / "new.nbvdb") + " --no-figures --out " +
                                  (dir_ / "run").string(),
                              "view 2/", "INT");
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_THAT(r.output, AllOf(HasSubstr("interrupted while training"), Not(HasSubstr("figures"))));
  EXPECT_LT(stop_seconds_, 10.0) << r.output;
}

// The output path was checked only after 25 s of training.
TEST_F(NbvBadInput, TrainIntoADirectoryFailsBeforeTraining) {
  fs::create_directories(dir_ / "db_dir");
  const auto r = Run(kNbv + " train " + NBV_SOURCE_DIR +
                     "/experiments/configs/paper_box4.yaml --quiet --out " + (dir_ / "db_dir").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, AllOf(HasSubstr((dir_ / "db_dir").string()), HasSubstr("is a directory")));
  EXPECT_LT(seconds_, 10.0) << r.output;
  const auto m = Run(kNbv + " train --models " + NBV_SOURCE_DIR +
                     "/assets/models/box4/models.yaml --quiet --out " + (dir_ / "db_dir").string());
  EXPECT_EQ(m.exit_code, 1) << m.output;
  EXPECT_THAT(m.output, HasSubstr("is a directory"));
  EXPECT_LT(seconds_, 10.0) << m.output;
}

TEST_F(NbvBadInput, RunWhoseDatabasePathIsADirectoryFailsBeforeRetraining) {
  fs::create_directories(dir_ / "db_dir");
  const auto r = Run(kNbv + " run " + Config(dir_ / "db_dir") + " --no-figures --quiet --out " +
                     (dir_ / "run").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, AllOf(HasSubstr("is a directory"), Not(HasSubstr("view 1/"))));
  EXPECT_LT(seconds_, 10.0) << r.output;
}

TEST_F(NbvBadInput, TrainIntoAReadOnlyFolderFailsBeforeTraining) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into a read-only folder";
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const auto r = Run(kNbv + " train " + NBV_SOURCE_DIR +
                     "/experiments/configs/paper_box4.yaml --quiet --out " +
                     (dir_ / "ro" / "db.nbvdb").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is not writable"));
  EXPECT_LT(seconds_, 10.0) << r.output;
}

// It printed "training the model database" first, then failed.
TEST_F(NbvBadInput, HardwareRunWithACorruptDatabaseDoesNotAnnounceTraining) {
  std::ofstream(dir_ / "bad.nbvdb") << "not a database";
  const auto r = Run(kNbv + " run " + Config(dir_ / "bad.nbvdb") +
                     " --backend hw --no-figures --quiet --out " + (dir_ / "run").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, AllOf(HasSubstr("wrong magic"), HasSubstr("train it first"),
                              Not(HasSubstr("training the model database"))));
}

// --board 100000x100000 ran out of memory.
TEST_F(NbvBadInput, CalibrateRejectsABoardOverTheLimit) {
  const auto r = Run(kNbv + " calibrate --left '" + (dir_ / "l*.png").string() + "' --right '" +
                     (dir_ / "r*.png").string() +
                     "' --board 100000x100000 --square 0.02 --out " + (dir_ / "c.yaml").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("chessboard cols = 100000 must be in [2, 100]"));
  EXPECT_LT(seconds_, 10.0);
}

// It said "0 not in range 0 to 1.8e308".
TEST_F(NbvBadInput, SweepWithZeroTrialsNamesTheRealRange) {
  const auto r = Run(kNbv + " sweep " + Config(dir_ / "db.nbvdb") + " --trials 0 --out " +
                     (dir_ / "sweep").string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, AllOf(HasSubstr("--trials"), HasSubstr("not in range 1 to 100000"),
                              Not(HasSubstr("1.8e"))));
}

}  // namespace
}  // namespace nbv
