#include "nbv/core/opencv_yaml_text.h"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace nbv {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kKeys = "image_width: 320\nimage_height: 240\n";

TEST(OpenCvYamlText, AcceptsWhatFileStorageWritesAndTheShippedCalibrations) {
  const fs::path written = fs::path(testing::TempDir()) / "opencv_yaml_text_written.yaml";
  {
    cv::FileStorage out(written.string(), cv::FileStorage::WRITE);
    out << "image_width" << 320 << "K" << cv::Mat(cv::Matx33d(1, 0, 2, 0, 3, 4, 0, 0, 1));
    out << "nested" << "{" << "a" << 1 << "list" << "[" << 1 << 2 << "]" << "}";
  }
  EXPECT_EQ(FindOpenCvYamlTextProblem(ReadText(written)), "") << ReadText(written);
  for (const auto& entry :
       fs::directory_iterator(fs::path(NBV_SOURCE_DIR) / "assets" / "calibration")) {
    EXPECT_EQ(FindOpenCvYamlTextProblem(ReadText(entry.path())), "") << entry.path();
  }
}

TEST(OpenCvYamlText, AcceptsTheLinesAroundTheKeysThatOpenCvSkips) {
  EXPECT_EQ(FindOpenCvYamlTextProblem(kKeys), "");                              // no header
  EXPECT_EQ(FindOpenCvYamlTextProblem("%YAML 1.2\n" + kKeys), "");              // no '---'
  EXPECT_EQ(FindOpenCvYamlTextProblem("%YAML:1.0\n--- # c\n\n# x\t\n" + kKeys), "");
  EXPECT_EQ(FindOpenCvYamlTextProblem("%YAML:1.0\r\n---\r\nimage_width: 320\r\n"), "");
  EXPECT_EQ(FindOpenCvYamlTextProblem("%YAML:1.0\n---\nwho: M\xc3\xbcller \xf0\n"), "")
      << "bytes above 0x7f are text to OpenCV";
  EXPECT_EQ(FindOpenCvYamlTextProblem(""), "");
}

TEST(OpenCvYamlText, RejectsASecondDocumentNamingItsLine) {
  // After '...' OpenCV looks for the next document: the case that hangs it.
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---\na: 1\n...\n-x\n"),
              HasSubstr("line 4: '...' ends the YAML document"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---\na: 1\n---\nb: 2\n"),
              HasSubstr("line 4: a second YAML document ('---')"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("---\n---\na: 1\n"),
              HasSubstr("line 2: a second YAML document"));
}

TEST(OpenCvYamlText, RejectsARootThatALessIndentedLineCouldEnd) {
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---%YAML:1.0\n---\n-- x\n"),
              HasSubstr("line 2: text after '---' on its line ('%YAML:1.0')"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---\n  a: 1\n-- \n-q\n"),
              HasSubstr("line 3: the first key is indented by 2 characters"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---\n- 1\n"),
              HasSubstr("line 3: the top level starts with '-'"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n[1, 2]\n"),
              HasSubstr("line 2: the top level starts with '['"));
}

TEST(OpenCvYamlText, RejectsControlBytesAndTheOtherParsers) {
  EXPECT_THAT(FindOpenCvYamlTextProblem(std::string("a: 1\nb: \0 2\n", 12)),
              HasSubstr("line 2: control byte 0x00 at column 4"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("a: 1\rb: 2\n"),
              HasSubstr("line 1: control byte 0x0d at column 5"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("<?xml version=\"1.0\"?>\n<opencv_storage/>\n"),
              HasSubstr("line 1: OpenCV would read the file as XML"));
  EXPECT_THAT(FindOpenCvYamlTextProblem("{\"a\": 1}\n"),
              HasSubstr("line 1: OpenCV would read the file as JSON"));
}

TEST(OpenCvYamlText, RejectsAnEmptyKeyAtTheStartOfALine) {
  // OpenCV 4.6 throws std::length_error on it (fuzzing found it in a nested map).
  EXPECT_THAT(FindOpenCvYamlTextProblem("%YAML:1.0\n---\nP1:\n   rows: 6\n   :\n"),
              HasSubstr("line 5: an empty key (':' with no name before it)"));
  EXPECT_THAT(FindOpenCvYamlTextProblem(":\n"), HasSubstr("line 1: an empty key"));
}

// The reason for the check: OpenCV's own parser never returns on this text (a document
// after '...' that starts with '-' but not '---'). Should an OpenCV upgrade fix it, this
// fails, and the check may be relaxed.
TEST(OpenCvYamlTextDeathTest, OpenCvsParserHangsOnATextTheCheckRejects) {
  const std::string text = "%YAML:1.0\n---\na: 1\n...\n-x\n";
  ASSERT_NE(FindOpenCvYamlTextProblem(text), "");
  const fs::path path = fs::path(testing::TempDir()) / "opencv_yaml_text_hang.yaml";
  std::ofstream(path) << text;
  EXPECT_EXIT(
      {
        ::alarm(2);  // the default action of SIGALRM ends the child
        cv::FileStorage storage;
        try {
          storage.open(path.string(), cv::FileStorage::READ);
        } catch (const cv::Exception&) {
        }
        std::exit(0);
      },
      ::testing::KilledBySignal(SIGALRM), "");
}

}  // namespace
}  // namespace nbv
