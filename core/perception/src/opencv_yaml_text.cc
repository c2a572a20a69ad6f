#include "nbv/core/opencv_yaml_text.h"

#include <cstdio>

namespace nbv {
namespace {

constexpr const char* kShape =
    "an OpenCV YAML file is '%YAML:1.0', '---', then one map of 'key: value' lines starting "
    "at column 0";

std::string AtLine(int line, const std::string& what) {
  return "line " + std::to_string(line) + ": " + what;
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

}  // namespace

std::string FindOpenCvYamlTextProblem(std::string_view text) {
  // cv::FileStorage picks its parser from the first bytes: XML and JSON are other parsers.
  if (StartsWith(text, "<?xml")) {
    return AtLine(1, "OpenCV would read the file as XML ('<?xml'); " + std::string(kShape));
  }
  if (StartsWith(text, "{")) {
    return AtLine(1, "OpenCV would read the file as JSON ('{'); " + std::string(kShape));
  }
  bool document_started = false;  // the '---' line was seen
  bool keys_started = false;      // the first line of the root map was seen
  int number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    ++number;
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CR LF
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c < 0x20 && c != '\t') {
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02x", c);
        return AtLine(number, "control byte " + std::string(byte) + " at column " +
                                  std::to_string(i + 1) +
                                  "; only printable text, tabs and line ends are allowed");
      }
    }
    if (StartsWith(line, "...")) {
      return AtLine(number, "'...' ends the YAML document, and OpenCV's parser can hang on what "
                            "follows; a calibration is one document (" +
                                std::string(kShape) + ")");
    }
    if (StartsWith(line, "---")) {
      if (document_started || keys_started) {
        return AtLine(number, "a second YAML document ('---'); a calibration is one document (" +
                                  std::string(kShape) + ")");
      }
      const std::size_t rest = line.find_first_not_of(' ', 3);
      if (rest != std::string_view::npos && line[rest] != '#') {
        return AtLine(number, "text after '---' on its line ('" +
                                  std::string(line.substr(rest, 20)) +
                                  "'); the keys go on the lines below, at column 0");
      }
      document_started = true;
      continue;
    }
    const std::size_t first = line.find_first_not_of(" \t");
    if (first != std::string_view::npos && line[first] == ':') {
      // OpenCV 4.6's parseKey walks back from ':' over the spaces before it without
      // checking that a key is left: a string of negative length (std::length_error).
      return AtLine(number, "an empty key (':' with no name before it); " + std::string(kShape));
    }
    if (keys_started) continue;
    if (first == std::string_view::npos || line[first] == '#') continue;  // blank, comment
    if (line[0] == '%') continue;                                         // a directive
    if (first != 0) {
      return AtLine(number, "the first key is indented by " + std::to_string(first) +
                                " characters; " + kShape);
    }
    if (line[0] == '-' || line[0] == '[' || line[0] == '{') {
      return AtLine(number, std::string("the top level starts with '") + line[0] +
                                "', a list or a flow collection; " + kShape);
    }
    keys_started = true;
  }
  return "";
}

}  // namespace nbv
