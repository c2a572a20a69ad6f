// The stereo pipeline on rendered scenes: the box4 models rendered off-screen (OSMesa),
// seen through the real SIFT stereo pipeline, checked against the renderer's depth.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/core/stereo_feature_extractor.h"
#include "rendered_scene.h"
#include "synthetic_stereo.h"

namespace nbv {
namespace {

using test::CameraAround;
using test::Render;
using test::Scene;

std::string Box1Mesh() { return std::string(NBV_SOURCE_DIR) + "/assets/models/box4/box1.obj"; }

double Median(std::vector<double> v) {
  EXPECT_FALSE(v.empty());
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(RenderedStereo, TriangulatedPointsAgreeWithRenderedDepthAtOneMetre) {
  // The nearest faces at about 1 m: the box's axis 1.15 m away, two faces at 45 degrees.
  const StereoCalibration calib_ = test::Bumblebee320();
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Scene s = Render(calib_, Box1Mesh(), X_WO, CameraAround(X_WO, 0.6, 1.15));
  const Measurement m = StereoFeatureExtractor().Extract(s.frame, calib_);
  std::vector<double> depth_errors, point_errors;
  for (const StereoFeature& f : m.features) {
    const int u = static_cast<int>(std::lround(f.uv.x())), v = static_cast<int>(std::lround(f.uv.y()));
    if (u < 1 || v < 1 || u >= calib_.size.width - 1 || v >= calib_.size.height - 1) continue;
    if (s.labels.at<uchar>(v, u) != 1) continue;  // on the object
    // Away from depth edges: the 3x3 neighbourhood is one surface.
    double lo = 1e9, hi = -1e9;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        lo = std::min<double>(lo, s.depth.at<float>(v + dv, u + du));
        hi = std::max<double>(hi, s.depth.at<float>(v + dv, u + du));
      }
    if (hi - lo > 0.02) continue;
    cv::Mat z;
    cv::getRectSubPix(s.depth, cv::Size(1, 1), cv::Point2f(static_cast<float>(f.uv.x()), static_cast<float>(f.uv.y())), z);
    const double depth = z.at<float>(0, 0);
    depth_errors.push_back(std::abs(f.p_C.z() - depth));
    const Eigen::Vector3d truth(depth * (f.uv.x() - calib_.cx()) / calib_.fx(),
                                depth * (f.uv.y() - calib_.cy()) / calib_.fy(), depth);
    point_errors.push_back((f.p_C - truth).norm());
  }
  ASSERT_GT(depth_errors.size(), 60u) << "too few stereo features on the rendered box";
  std::cout << depth_errors.size() << " features on the box: median |Z - depth| "
            << Median(depth_errors) << " m, median 3-D error " << Median(point_errors) << " m\n";
  EXPECT_LT(Median(depth_errors), 0.01) << "median |Z - rendered depth| (m)";
  EXPECT_LT(Median(point_errors), 0.01) << "median 3-D error (m)";
}

}  // namespace
}  // namespace nbv
