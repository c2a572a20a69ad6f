// Bad input to the config loader that used to run on (with a default, or for minutes):
// each must fail at once, naming the file, the line and the key.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/model_set_yaml.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class BadConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nbv_bad_input_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A box4 config (line 1: models:, line 2: true_model:) followed by `body`.
  std::string Write(const std::string& body) {
    const fs::path p = dir_ / "exp.yaml";
    std::ofstream(p) << "models: " << NBV_SOURCE_DIR << "/assets/models/box4/models.yaml\n"
                     << "true_model: box1\n"
                     << body;
    return p.string();
  }
  std::string Error(const std::string& body, const std::vector<std::string>& overrides = {}) {
    return test::ErrorOf<std::runtime_error>([&] { LoadExperimentConfig(Write(body), overrides); });
  }
  fs::path dir_;
};

TEST_F(BadConfig, TheGoodConfigLoads) {
  EXPECT_EQ(LoadExperimentConfig(Write("planner:\n  particles: 50\n")).planner.tracker.filter.num_particles,
            50);
}

// Both ran with the default of 500 particles.
TEST_F(BadConfig, EmptyValueInTheFileOrInSetIsAnError) {
  EXPECT_THAT(Error("planner:\n  particles: ~\n"),
              AllOf(HasSubstr("exp.yaml:4"), HasSubstr("planner.particles"), HasSubstr("no value")));
  EXPECT_THAT(Error("planner:\n  particles:\n"),
              AllOf(HasSubstr("exp.yaml:4"), HasSubstr("planner.particles"), HasSubstr("no value")));
  EXPECT_THAT(Error("", {"planner.particles="}),
              AllOf(HasSubstr("--set 'planner.particles='"), HasSubstr("no value")));
}

// The first value was kept silently.
TEST_F(BadConfig, RepeatedKeyIsAnErrorNamingFileAndBothLines) {
  EXPECT_THAT(Error("planner:\n  particles: 50\n  particles: 70\n"),
              AllOf(HasSubstr("exp.yaml:5"), HasSubstr("'planner.particles' is given twice"),
                    HasSubstr("first on line 4")));
  EXPECT_THAT(Error("seed: 1\nseed: 2\n"),
              AllOf(HasSubstr("exp.yaml:4"), HasSubstr("'seed' is given twice")));
}

// The error cited the anchor's line, not where the alias is used.
TEST_F(BadConfig, ErrorInAnAliasedValueCitesTheLineThatUsesIt) {
  EXPECT_THAT(Error("backend: &b sim\nplanner:\n  particles: *b\n"),
              AllOf(HasSubstr("exp.yaml:5"), HasSubstr("planner.particles"), HasSubstr("'sim'")));
}

// A 50 MB list ran for minutes at 1.5 GB per 5 MB.
TEST_F(BadConfig, FileOverTheSizeLimitFailsBeforeParsing) {
  std::string list = "training:\n  distances_m: [";
  while (list.size() < 300 * 1024) list += "1.0, ";
  list += "1.0]\n";
  EXPECT_THAT(Error(list), AllOf(HasSubstr("exp.yaml"), HasSubstr("bytes is more than"),
                                 HasSubstr("262144 bytes")));
}

TEST_F(BadConfig, ListOverTheLengthLimitIsAnError) {
  std::string list = "training:\n  distances_m: [";
  for (int i = 0; i < 10001; ++i) list += "1,";
  list += "1]\n";
  EXPECT_THAT(Error(list), AllOf(HasSubstr("exp.yaml:4"), HasSubstr("training.distances_m"),
                                 HasSubstr("10002 entries, more than 10000")));
}

TEST_F(BadConfig, ConfigThatIsADirectoryOrUnreadableSaysSo) {
  try {
    LoadExperimentConfig(dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("not a regular file"), Not(HasSubstr("malformed"))));
  }
  if (::geteuid() == 0) GTEST_SKIP() << "root reads a file without read permission";
  const std::string path = Write("");
  fs::permissions(path, fs::perms::none);
  try {
    LoadExperimentConfig(path);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    // It said "malformed YAML: bad file".
    EXPECT_THAT(e.what(), AllOf(HasSubstr("cannot read"), HasSubstr("ermission"),
                                Not(HasSubstr("malformed"))));
  }
}

}  // namespace
}  // namespace nbv::experiments
