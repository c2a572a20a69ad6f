// Replays the fuzz corpus (tests/fuzz/corpus/<target>/) through the fuzz targets' entry
// points in the normal build: every seed and every input a fuzzer ever found stays a test.
// A file named valid_* must be accepted (the seeds start the fuzzer past the loaders'
// first checks); every other file must be rejected with an error naming the file.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fuzz_inputs.h"

namespace nbv::fuzz {
namespace {
namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kCorpus = fs::path(NBV_SOURCE_DIR) / "tests" / "fuzz" / "corpus";

std::vector<std::uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> TargetNames() {
  std::vector<std::string> names;
  std::istringstream in(NBV_FUZZ_TARGETS);
  for (std::string name; std::getline(in, name, ',');) names.push_back(name);
  return names;
}

TEST(FuzzCorpus, EveryTargetHasSeedsAndEveryFileGetsItsVerdict) {
  const std::vector<std::string> targets = TargetNames();
  ASSERT_EQ(targets.size(), 6u);
  for (const std::string& target : targets) {
    int valid = 0;
    int files = 0;
    for (const auto& entry : fs::directory_iterator(kCorpus / target)) {
      const std::string name = entry.path().filename().string();
      SCOPED_TRACE(target + "/" + name);
      const std::vector<std::uint8_t> bytes = ReadBytes(entry.path());
      std::string verdict;
      ASSERT_NO_THROW(verdict = TargetNamed(target)(bytes));
      ++files;
      if (name.rfind("valid_", 0) == 0) {
        ++valid;
        EXPECT_EQ(verdict, "") << "a valid_ seed is rejected";
      } else {
        EXPECT_NE(verdict, "") << "accepted, but not named valid_";
      }
    }
    EXPECT_GE(valid, 1) << target << " has no valid_ seed";
    EXPECT_GE(files, valid);
  }
}

TEST(FuzzCorpus, UnknownTargetNameIsAnError) {
  EXPECT_THROW(TargetNamed("nope"), std::invalid_argument);
}

TEST(FuzzCorpus, ConfigOverridesFollowTheFileAfterNulBytes) {
  // paper_box4 with --set planner.particles=50: accepted; with planner.particles=0 the
  // error names the key and its range.
  std::vector<std::uint8_t> bytes = ReadBytes(kCorpus / "config" / "valid_paper_box4");
  const std::string bad = std::string(1, '\0') + "planner.particles=0";
  bytes.insert(bytes.end(), bad.begin(), bad.end());
  EXPECT_THAT(LoadConfig(bytes), HasSubstr("particles"));
}

TEST(FuzzCorpus, DatabasePayloadModeWrapsAValidChecksum) {
  // The seed file's payload (after the 20-byte header, before the 8-byte checksum),
  // given to the payload mode (first byte odd), loads as the file itself does.
  const std::vector<std::uint8_t> file = ReadBytes(kCorpus / "database" / "valid_file");
  ASSERT_GT(file.size(), 29u);
  std::vector<std::uint8_t> payload = {0x01};
  payload.insert(payload.end(), file.begin() + 21, file.end() - 8);
  EXPECT_EQ(LoadDatabase(payload), "");
  payload.back() ^= 0x40;  // still a valid checksum, now a corrupt payload
  EXPECT_NE(LoadDatabase(payload), "");
}

// Findings of the fuzz targets, each kept as its corpus file and stated here.

std::string Replay(const std::string& target, const std::string& file) {
  const std::vector<std::uint8_t> bytes = ReadBytes(kCorpus / target / file);
  EXPECT_FALSE(bytes.empty()) << target << "/" << file << " is missing or empty";
  return TargetNamed(target)(bytes);
}

TEST(FuzzFinding, SetOnAConfigThatIsNotAMapNamesTheFile) {
  // Was yaml-cpp's raw "operator[] call on a scalar (key: "planner")": the file parses as
  // one scalar and --set planner.particles=50 indexed into it.
  EXPECT_THAT(Replay("config", "set_into_a_file_that_is_a_scalar"),
              AllOf(HasSubstr("fuzz.yaml:2"), HasSubstr("must be a map of keys")));
}

TEST(FuzzFinding, DatabaseFeatureCountBeyondThePayloadFailsBeforeAllocating) {
  // Was an out-of-memory: a model announcing millions of features of a 100000-float
  // descriptor allocated terabytes before reading any.
  EXPECT_THAT(Replay("database", "feature_count_beyond_the_payload"),
              AllOf(HasSubstr("database.nbvdb"), HasSubstr("truncated"),
                    HasSubstr("announces"), HasSubstr("features of")));
}

TEST(FuzzFinding, CalibrationWhoseTopLevelIsNotAMapNamesTheFile) {
  // Was OpenCV's raw "Assertion failed: isMap() in function 'operator[]'".
  EXPECT_THAT(Replay("calibration", "top_level_not_a_map"),
              AllOf(HasSubstr("calibration.yaml"), HasSubstr("must be a map of keys")));
}

TEST(FuzzFinding, CalibrationMatrixSizeIsCheckedBeforeOpenCvAllocatesIt) {
  // Was an out-of-memory: P2's "cols:(4" became 2147483647 columns, 51 GB, in OpenCV.
  EXPECT_THAT(Replay("calibration", "matrix_cols_not_a_number"),
              AllOf(HasSubstr("calibration.yaml"), HasSubstr("key 'P2' must be a 3x4"),
                    HasSubstr("cols the text '(4'")));
}

}  // namespace
}  // namespace nbv::fuzz
