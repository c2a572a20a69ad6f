#pragma once
// Chessboard stereo views rendered with OpenCV from known poses (a planar board through a
// known pinhole pair, cv::warpPerspective at 2x then area-downsampled), for calibration
// tests. Stands in for the simulator's renderer until that lands on main.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace nbv::test {

struct StereoRig {
  Eigen::Matrix3d K = (Eigen::Matrix3d() << 256, 0, 160, 0, 256, 120, 0, 0, 1).finished();
  cv::Size size{320, 240};
  double baseline_m = 0.12;
  /// Right camera orientation relative to the left (a real rig is never perfectly parallel).
  Eigen::Matrix3d R_LR = (Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(0.008, Eigen::Vector3d::UnitX()) *
                          Eigen::AngleAxisd(0.005, Eigen::Vector3d::UnitZ()))
                             .toRotationMatrix();
  /// p_L of the right camera's centre: +baseline along the left x axis.
  Eigen::Vector3d p_LR() const { return Eigen::Vector3d(baseline_m, 0, 0); }
};

struct ChessboardViews {
  std::vector<cv::Mat> left, right;
  std::vector<Eigen::Isometry3d> X_LBoard;  ///< board pose in the left camera per view
};

/// Board texture: (cols+1) x (rows+1) squares of `px` pixels plus a one-square white margin.
inline cv::Mat BoardTexture(int cols, int rows, int px) {
  cv::Mat tex((rows + 3) * px, (cols + 3) * px, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c)
      if ((r + c) % 2 == 0) tex(cv::Rect((c + 1) * px, (r + 1) * px, px, px)).setTo(0);
  return tex;
}

/// Renders the board (inner corner (0,0) at the board origin, corners along +x, +y at
/// `square` m) seen by a camera with intrinsics K at pose X_CBoard.
inline cv::Mat RenderBoard(const cv::Mat& texture, int px, double square, const Eigen::Matrix3d& K,
                           cv::Size size, const Eigen::Isometry3d& X_CBoard) {
  // Texture pixel centre (u, v) -> board point (((u + 0.5)/px - 2) * square, ..., 0): the
  // first inner corner sits two squares (margin + first square) from the texture corner.
  const double offset = (0.5 / px - 2.0) * square;
  Eigen::Matrix3d A;
  A << square / px, 0, offset, 0, square / px, offset, 0, 0, 1;
  Eigen::Matrix3d Rt;
  Rt.col(0) = X_CBoard.linear().col(0);
  Rt.col(1) = X_CBoard.linear().col(1);
  Rt.col(2) = X_CBoard.translation();
  // Supersample 2x: big pixel centres map to small ones by x_small = (x_big - 0.5) / 2.
  Eigen::Matrix3d K2 = K;
  K2.row(0) *= 2;
  K2.row(1) *= 2;
  K2(0, 2) = 2 * K(0, 2) + 0.5;
  K2(1, 2) = 2 * K(1, 2) + 0.5;
  const Eigen::Matrix3d H = K2 * Rt * A;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat big, small;
  cv::warpPerspective(texture, big, Hcv, cv::Size(size.width * 2, size.height * 2),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::resize(big, small, size, 0, 0, cv::INTER_AREA);
  cv::Mat bgr;
  cv::cvtColor(small, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

/// `count` views from seeded random board poses, all corners (with margin) inside both images.
inline ChessboardViews MakeChessboardViews(const StereoRig& rig, int cols, int rows, double square,
                                           int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tilt(-0.45, 0.45), spin(-0.3, 0.3), depth(0.45, 0.8),
      shift(-0.08, 0.08);
  const int px = 32;
  const cv::Mat texture = BoardTexture(cols, rows, px);
  ChessboardViews views;
  const Eigen::Isometry3d X_RL = [&] {
    Eigen::Isometry3d X_LR = Eigen::Isometry3d::Identity();
    X_LR.linear() = rig.R_LR;
    X_LR.translation() = rig.p_LR();
    return X_LR.inverse();
  }();
  const Eigen::Vector3d centre((cols - 1) * square / 2, (rows - 1) * square / 2, 0);
  while (static_cast<int>(views.left.size()) < count) {
    Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
    X_LB.linear() = (Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(spin(rng), Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
    // Board centre in front of the rig's midpoint.
    const Eigen::Vector3d p_centre(rig.baseline_m / 2 + shift(rng), shift(rng), depth(rng));
    X_LB.translation() = p_centre - X_LB.linear() * centre;
    bool visible = true;
    for (const Eigen::Isometry3d& X_CB : {X_LB, X_RL * X_LB}) {
      for (double x : {-1.5 * square, (cols + 0.5) * square})
        for (double y : {-1.5 * square, (rows + 0.5) * square}) {
          const Eigen::Vector3d p = X_CB * Eigen::Vector3d(x, y, 0);
          const Eigen::Vector3d uv = rig.K * p;
          const double u = uv.x() / uv.z(), v = uv.y() / uv.z();
          if (p.z() <= 0 || u < 4 || v < 4 || u > rig.size.width - 5 || v > rig.size.height - 5) {
            visible = false;
          }
        }
    }
    if (!visible) continue;
    views.left.push_back(RenderBoard(texture, px, square, rig.K, rig.size, X_LB));
    views.right.push_back(RenderBoard(texture, px, square, rig.K, rig.size, X_RL * X_LB));
    views.X_LBoard.push_back(X_LB);
  }
  return views;
}

}  // namespace nbv::test
