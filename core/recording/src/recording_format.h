#pragma once

#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

namespace nbv::internal {

// One rigid transform as its 3x4 matrix, row-major, in %.17g (so doubles round-trip
// exactly and a replay sees bit-identical poses), or twelve "-" when absent.
inline std::string FormatPose(const std::optional<Eigen::Isometry3d>& X) {
  std::string out;
  char buf[40];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (X) std::snprintf(buf, sizeof(buf), "%.17g", X->matrix()(r, c));
      if (!out.empty()) out.push_back(' ');
      out.append(X ? buf : "-");
    }
  }
  return out;
}

inline std::optional<Eigen::Isometry3d> ParsePose(std::istringstream& in) {
  std::string token[12];
  for (std::string& t : token) in >> t;
  if (!in) throw std::invalid_argument("short pose");
  if (token[0] == "-") return std::nullopt;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = std::stod(token[4 * r + c]);
  }
  return X;
}

inline std::string FrameName(const char* side, int index) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s_%06d.png", side, index);
  return buf;
}

}  // namespace nbv::internal
