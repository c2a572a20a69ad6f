// Rendered-scene tests of the OSMesa stereo renderer: real meshes from the box4 assets,
// real off-screen rendering, geometry checked against an independent pinhole projection.
#include "nbv/sim/stereo_renderer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/core/stereo_calibration.h"

namespace nbv::sim {
namespace {

const std::string kBox4 = std::string(NBV_SOURCE_DIR) + "/assets/models/box4/";
constexpr double kBoxX = 0.30, kBoxY = 0.30, kBoxZ = 0.40;

StereoCalibration Bumblebee320() {
  return LoadStereoCalibration(std::string(NBV_SOURCE_DIR) +
                               "/assets/calibration/bumblebee2_320x240.yaml");
}

// A camera at `eye` looking at `target` with z up: optical frame (z forward, x right, y down).
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

// Independent pinhole projection of p_W.
Eigen::Vector2d Project(const StereoCalibration& c, const Eigen::Isometry3d& X_WC,
                        const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  return Eigen::Vector2d(c.fx() * p_C.x() / p_C.z() + c.cx(), c.fy() * p_C.y() / p_C.z() + c.cy());
}

std::vector<Eigen::Vector3d> BoxCorners_O() {
  std::vector<Eigen::Vector3d> corners;
  for (double x : {-kBoxX / 2, kBoxX / 2})
    for (double y : {-kBoxY / 2, kBoxY / 2})
      for (double z : {0.0, kBoxZ}) corners.emplace_back(x, y, z);
  return corners;
}

TEST(StereoRenderer, BoxCornersLandWithinOnePixelOfPinholeProjection) {
  const StereoCalibration calibration = Bumblebee320();
  StereoRenderer renderer(calibration);
  const int mesh = renderer.AddMesh(kBox4 + "box1.obj");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.05, -0.03, 0.10);
  renderer.AddInstance(mesh, X_WO, 7);
  // Off-centre and from above, so that the silhouette has six corners and is asymmetric
  // top/bottom (a vertical flip of the rows would fail this test).
  const Eigen::Isometry3d X_WC = LookAt({0.9, 0.3, 0.55}, {0.0, 0.0, 0.22});
  const RenderedStereo r = renderer.Render(X_WC);
  ASSERT_EQ(r.labels.type(), CV_8U);

  std::vector<cv::Point2f> projected;
  for (const Eigen::Vector3d& p_O : BoxCorners_O()) {
    const Eigen::Vector2d uv = Project(calibration, X_WC, X_WO * p_O);
    projected.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(projected, hull);
  ASSERT_GE(hull.size(), 6u);
  int inside = 0, outside = 0, wrong = 0;
  for (int v = 0; v < r.labels.rows; ++v) {
    for (int u = 0; u < r.labels.cols; ++u) {
      const double d = cv::pointPolygonTest(hull, cv::Point2f(static_cast<float>(u),
                                                              static_cast<float>(v)), true);
      const bool labelled = r.labels.at<uchar>(v, u) == 7;
      if (d > 1.0) {
        ++inside;
        if (!labelled) ++wrong;
      } else if (d < -1.0) {
        ++outside;
        if (labelled) ++wrong;
      }
    }
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 20000);
  EXPECT_EQ(wrong, 0) << "pixels more than 1 px from the projected silhouette with the "
                         "wrong label";
  // Each silhouette corner: a labelled pixel within 1 px of it.
  for (const cv::Point2f& corner : hull) {
    double best = 1e9;
    for (int v = std::max(0, int(corner.y) - 3); v <= std::min(239, int(corner.y) + 3); ++v)
      for (int u = std::max(0, int(corner.x) - 3); u <= std::min(319, int(corner.x) + 3); ++u)
        if (r.labels.at<uchar>(v, u) == 7) best = std::min(best, std::hypot(double(u) - corner.x, double(v) - corner.y));
    EXPECT_LT(best, 1.0) << "corner at " << corner;
  }
}

TEST(StereoRenderer, RowsComeOutTopFirst) {
  // A box above the optical axis shows in the upper rows; the area below it is empty.
  const StereoCalibration calibration = Bumblebee320();
  StereoRenderer renderer(calibration);
  const int mesh = renderer.AddBox({0.2, 0.2, 0.2}, {1, 0, 0});
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.translation() = Eigen::Vector3d(0, 0, 0.5);  // above the camera's height
  renderer.AddInstance(mesh, X_WM, 3);
  const Eigen::Isometry3d X_WC = LookAt({1.5, 0, 0.0}, {0, 0, 0.0});
  const RenderedStereo r = renderer.Render(X_WC);
  // Seen from below: the silhouette runs from the near top edge to the far bottom edge.
  const double v_top = Project(calibration, X_WC, {0.1, 0, 0.6}).y();
  const double v_bottom = Project(calibration, X_WC, {-0.1, 0, 0.4}).y();
  ASSERT_LT(v_bottom, calibration.cy());
  const int u = static_cast<int>(std::lround(calibration.cx()));
  EXPECT_EQ(r.labels.at<uchar>(static_cast<int>((v_top + v_bottom) / 2), u), 3);
  EXPECT_EQ(r.labels.at<uchar>(static_cast<int>(v_bottom) + 3, u), 0);
  EXPECT_EQ(r.labels.at<uchar>(static_cast<int>(v_top) - 3, u), 0);
  // Red in RGB is (0, 0, >0) in BGR.
  const cv::Vec3b px = r.left.at<cv::Vec3b>(static_cast<int>((v_top + v_bottom) / 2), u);
  EXPECT_GT(px[2], 100);
  EXPECT_EQ(px[0], 0);
  EXPECT_EQ(px[1], 0);
}

TEST(StereoRenderer, WhereSurfacesMeetAtEqualDepthTheInstanceAddedFirstWins) {
  // Two boxes of one mesh at one pose: every pixel of them is a tie. The renderer draws
  // the last added first (early depth rejection of what the background hides) and must
  // still give the image of drawing them in the order added with a strict depth test: the
  // first added (label 1) everywhere, never the second (label 2).
  const StereoCalibration calibration = Bumblebee320();
  StereoRenderer renderer(calibration);
  const int red = renderer.AddBox({0.2, 0.2, 0.2}, {1.0, 0.0, 0.0});
  const int blue = renderer.AddBox({0.2, 0.2, 0.2}, {0.0, 0.0, 1.0});
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  renderer.AddInstance(red, X_WO, 1);
  renderer.AddInstance(blue, X_WO, 2);
  const RenderedStereo r =
      renderer.Render(LookAt({0.8, 0.3, 0.5}, {0, 0, 0.1}), RenderRequest{false, true});
  const int first = cv::countNonZero(r.labels == 1);
  EXPECT_GT(first, 2000);  // the box fills a good part of the view
  EXPECT_EQ(cv::countNonZero(r.labels == 2), 0);
  // And the colour is the red box's there.
  cv::Mat bgr[3];
  cv::split(r.left, bgr);
  EXPECT_EQ(cv::countNonZero((r.labels == 1) & (bgr[0] > bgr[2])), 0);
}

TEST(StereoRenderer, DepthIsTheDistanceAlongTheOpticalAxis) {
  // A face of the box fronto-parallel at a known distance: depth = that distance.
  const StereoCalibration calibration = Bumblebee320();
  StereoRenderer renderer(calibration);
  const int mesh = renderer.AddMesh(kBox4 + "box2.obj");
  renderer.AddInstance(mesh, Eigen::Isometry3d::Identity(), 1);
  const double distance = 1.1;  // camera on +x looking at the +x face (x = 0.15)
  const Eigen::Isometry3d X_WC = LookAt({0.15 + distance, 0, 0.2}, {0, 0, 0.2});
  const RenderedStereo r = renderer.Render(X_WC);
  ASSERT_EQ(r.depth.type(), CV_32F);
  int checked = 0;
  for (int v = 0; v < 240; v += 7) {
    for (int u = 0; u < 320; u += 7) {
      if (r.labels.at<uchar>(v, u) != 1) {
        EXPECT_TRUE(std::isinf(r.depth.at<float>(v, u))) << u << "," << v;
        continue;
      }
      EXPECT_NEAR(r.depth.at<float>(v, u), distance, 1e-3) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

// Sub-pixel disparity of left pixel (u, v) by SSD over a (2h+1)^2 patch, searched in
// 0.02 px steps in [d0 - 2, d0 + 2] with bilinear sampling of the right image.
double MatchDisparity(const cv::Mat& left, const cv::Mat& right, int u, int v, int h, double d0) {
  double best_d = d0, best_cost = 1e30;
  for (double d = d0 - 2.0; d <= d0 + 2.0; d += 0.02) {
    double cost = 0;
    for (int j = -h; j <= h; ++j) {
      const float* lrow = left.ptr<float>(v + j);
      const float* rrow = right.ptr<float>(v + j);
      for (int i = -h; i <= h; ++i) {
        const double x = u + i - d;
        const int x0 = static_cast<int>(std::floor(x));
        const double f = x - x0;
        const double value = (1 - f) * rrow[x0] + f * rrow[x0 + 1];
        const double e = lrow[u + i] - value;
        cost += e * e;
      }
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_d = d;
    }
  }
  return best_d;
}

TEST(StereoRenderer, DisparityAgreesWithDepth) {
  // d = fx * b / Z on textured pixels of a textured box seen obliquely (depth varies
  // across the faces), measured by sub-pixel block matching along the row.
  const StereoCalibration calibration = Bumblebee320();
  StereoRenderer renderer(calibration);
  const int mesh = renderer.AddMesh(kBox4 + "box3.obj");
  renderer.AddInstance(mesh, Eigen::Isometry3d::Identity(), 1);
  const Eigen::Isometry3d X_WC = LookAt({0.75, 0.45, 0.25}, {0, 0, 0.2});
  const RenderedStereo r = renderer.Render(X_WC);
  cv::Mat left, right;
  cv::cvtColor(r.left, left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(r.right, right, cv::COLOR_BGR2GRAY);
  left.convertTo(left, CV_32F);
  right.convertTo(right, CV_32F);
  const int h = 4;
  std::vector<double> errors;
  for (int v = 10; v < 230; v += 5) {
    for (int u = 40; u < 310; u += 5) {
      // Only patches wholly on the object, with texture.
      const cv::Rect patch(u - h, v - h, 2 * h + 1, 2 * h + 1);
      if (cv::countNonZero(r.labels(patch) == 1) != patch.area()) continue;
      cv::Scalar mean, stddev;
      cv::meanStdDev(left(patch), mean, stddev);
      if (stddev[0] < 25) continue;
      double zmin, zmax;
      cv::minMaxLoc(r.depth(patch), &zmin, &zmax);
      if (zmax - zmin > 0.02) continue;  // not across an edge of the box
      const double expected = calibration.fx() * calibration.baseline_m / r.depth.at<float>(v, u);
      if (u - expected - h - 3 < 0) continue;
      errors.push_back(std::abs(MatchDisparity(left, right, u, v, h, expected) - expected));
    }
  }
  ASSERT_GT(errors.size(), 100u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const double p95 = errors[errors.size() * 95 / 100];
  std::cout << "disparity error over " << errors.size() << " textured pixels: median "
            << median << " px, 95th percentile " << p95 << " px, max " << errors.back()
            << " px\n";
  EXPECT_LT(median, 0.15);
  EXPECT_LT(p95, 0.5) << "95th percentile of |disparity - fx b / Z| over " << errors.size()
                      << " textured pixels";
}

TEST(StereoRenderer, MissingMeshFileIsNamed) {
  StereoRenderer renderer(Bumblebee320());
  try {
    renderer.AddMesh("/nonexistent/dir/model.obj");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/model.obj"), std::string::npos)
        << e.what();
  }
}

TEST(StereoRenderer, UnreadableTextureIsNamed) {
  // A copy of box1 whose distinguishing texture is not a PNG.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "nbv_renderer_bad_texture";
  std::filesystem::create_directories(dir);
  for (const char* f : {"box1.obj", "box1.mtl", "lateral_a.png", "lateral_b.png",
                        "lateral_c.png", "top.png"}) {
    std::filesystem::copy_file(kBox4 + f, dir / f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  std::ofstream(dir / "distinct_box1.png") << "this is not a png";
  StereoRenderer renderer(Bumblebee320());
  try {
    renderer.AddMesh((dir / "box1.obj").string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("distinct_box1.png"), std::string::npos) << what;
    EXPECT_NE(what.find("box1.obj"), std::string::npos) << what;
  }
}

TEST(StereoRenderer, RejectsBadOptions) {
  StereoRendererOptions options;
  options.far_m = 0.01;
  try {
    StereoRenderer renderer(Bumblebee320(), options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("far_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nbv::sim
