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

// Findings of the fuzz targets: each kept as its corpus file, with what was wrong and
// the words its error must now have.
struct FindingCase {
  const char* target;
  const char* file;
  const char* was;
  std::vector<std::string> error_mentions;
};

const FindingCase kFindings[] = {
    {"config", "set_into_a_file_that_is_a_scalar",
     "yaml-cpp's raw \"operator[] call on a scalar (key: planner)\": the file parses as one "
     "scalar and --set planner.particles=50 indexed into it",
     {"fuzz.yaml:2", "must be a map of keys"}},
    {"database", "feature_count_beyond_the_payload",
     "out of memory: a model announcing millions of features of a 100000-float descriptor "
     "allocated terabytes before reading any",
     {"database.nbvdb", "truncated", "announces", "features of"}},
    {"calibration", "top_level_not_a_map",
     "OpenCV's raw \"Assertion failed: isMap() in function 'operator[]'\"; since the text "
     "check, its second '---' is named first",
     {"calibration.yaml", "line 4: a second YAML document ('---')"}},
    {"calibration", "matrix_cols_not_a_number",
     "out of memory: P2's \"cols:(4\" became 2147483647 columns, 51 GB, in OpenCV",
     {"calibration.yaml", "key 'P2' must be a 3x4", "cols the text '(4'"}},
    {"calibration", "several_documents_one_not_a_map",
     "OpenCV's raw isMap() assertion again: a key is looked up in every document; since the "
     "text check, the root after '---' on line 2 is named first",
     {"calibration.yaml", "line 2: text after '---' on its line"}},
    {"calibration", "opencv_parser_hang",
     "cv::FileStorage::open busy for ever: the root map after '---' on line 2 ends at the "
     "dedented '---' of line 3, and OpenCV's loop over the next document's directives never "
     "advances on line 5, '-- buML:1.0'",
     {"calibration.yaml", "line 2: text after '---' on its line ('%YAML:1.0')"}},
    {"calibration", "opencv_parser_hang_2",
     "the same hang, found in a second fuzzing run: the map ends at line 3, ']---', of "
     "which OpenCV skips three bytes and stops on the last '-'",
     {"calibration.yaml", "line 2: text after '---' on its line ('%YAML:1.0')"}},
    {"calibration", "empty_key_length_error",
     "a raw std::length_error (basic_string::_M_create) out of cv::FileStorage::open: OpenCV "
     "4.6 measures the empty key of line 8, '   :', backwards past its start",
     {"calibration.yaml", "line 8: an empty key"}},
    {"models", "key_that_is_a_list",
     "yaml-cpp's raw \"bad conversion\": the root map's second key, '? - name: box2' on line "
     "4, is a list, and the unknown-key check read every key as a string (CI, 2026-12-20)",
     {"models.yaml:4", "a key of the file is a list or map", "plain names"}},
};

TEST(FuzzFinding, EachFindingNowGetsAClearError) {
  for (const FindingCase& f : kFindings) {
    SCOPED_TRACE(std::string(f.target) + "/" + f.file + " (was " + f.was + ")");
    const std::vector<std::uint8_t> bytes = ReadBytes(kCorpus / f.target / f.file);
    ASSERT_FALSE(bytes.empty());
    std::string error;
    ASSERT_NO_THROW(error = TargetNamed(f.target)(bytes));
    for (const std::string& words : f.error_mentions) EXPECT_THAT(error, HasSubstr(words));
  }
}

}  // namespace
}  // namespace nbv::fuzz
