#include "nbv/core/detection_region.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace nbv {
namespace {

StereoCalibration Calibration() {
  StereoCalibration c;
  c.K << 256.0, 0.0, 160.0, 0.0, 256.0, 120.0, 0.0, 0.0, 1.0;
  c.baseline_m = 0.12;
  c.size = cv::Size(320, 240);
  return c;
}

// A 0.3 x 0.3 x 0.4 m box (O at its bottom face's centre) 1 m in front of a camera at the
// origin of W looking along W's z: C = W.
PredictedObject BoxAhead(const Eigen::Vector3d& t_WO = Eigen::Vector3d(0.0, -0.1, 1.0)) {
  PredictedObject o;
  o.box_O = Eigen::AlignedBox3d(Eigen::Vector3d(-0.15, -0.15, 0.0), Eigen::Vector3d(0.15, 0.15, 0.4));
  o.X_WO.translation() = t_WO;
  return o;
}

DetectionRegionOptions NoMargins() {
  DetectionRegionOptions o;
  o.margin_px = 0.0;
  return o;
}

TEST(PredictStereoRegion, WithoutMarginsIsTheBoundingRectangleOfTheProjectedCorners) {
  const StereoCalibration c = Calibration();
  const PredictedObject box = BoxAhead();
  const auto region = PredictStereoRegion({box}, Eigen::Isometry3d::Identity(), c, NoMargins());
  ASSERT_TRUE(region.has_value());
  // By hand: O's axes are C's, so the box spans x in [-0.15, 0.15], y in [-0.25, 0.05] and
  // z in [1.0, 1.4] in C; u = 160 + 256 x / z and v = 120 + 256 y / z are extreme on the
  // near face z = 1: u in [121.6, 198.4], v in [56, 132.8], rounded outwards.
  EXPECT_EQ(region->left, cv::Rect(cv::Point(121, 56), cv::Point(199, 133)));
  // Right: grown to the left by the largest disparity, fx b / z = 256 * 0.12 / 1 = 30.72.
  EXPECT_EQ(region->right, cv::Rect(cv::Point(90, 56), cv::Point(199, 133)));
}

TEST(PredictStereoRegion, GrowsByTheMarginAndThreeSigmaOfTheProjectedCovariance) {
  const StereoCalibration c = Calibration();
  PredictedObject box = BoxAhead();
  const auto tight = PredictStereoRegion({box}, Eigen::Isometry3d::Identity(), c, NoMargins());
  // 1 cm of translation sd along x: the nearest corners (z = 1) move by 2.56 px per sd.
  box.covariance(0, 0) = 0.01 * 0.01;
  DetectionRegionOptions o = NoMargins();
  o.margin_px = 5.0;
  const auto grown = PredictStereoRegion({box}, Eigen::Isometry3d::Identity(), c, o);
  ASSERT_TRUE(tight && grown);
  const double expected = 3.0 * 2.56 + 5.0;  // per side (px)
  EXPECT_NEAR(tight->left.x - grown->left.x, expected, 1.0);
  EXPECT_NEAR(grown->left.br().x - tight->left.br().x, expected, 1.0);
  EXPECT_NEAR(tight->left.y - grown->left.y, 5.0, 1.0) << "no sd along y: the margin only";
  // A rotation sd about the box's vertical (C's y) moves its far corners sideways.
  PredictedObject turned = BoxAhead();
  turned.covariance(4, 4) = 0.1 * 0.1;
  const auto yawed = PredictStereoRegion({turned}, Eigen::Isometry3d::Identity(), c, NoMargins());
  ASSERT_TRUE(yawed);
  EXPECT_GT(yawed->left.width, tight->left.width + 5) << "rotation uncertainty grows the region";
}

TEST(PredictStereoRegion, IsTheUnionOverObjects) {
  const StereoCalibration c = Calibration();
  const PredictedObject a = BoxAhead(Eigen::Vector3d(-0.3, -0.1, 1.5));
  const PredictedObject b = BoxAhead(Eigen::Vector3d(0.3, -0.1, 1.5));
  const auto ra = PredictStereoRegion({a}, Eigen::Isometry3d::Identity(), c, NoMargins());
  const auto rb = PredictStereoRegion({b}, Eigen::Isometry3d::Identity(), c, NoMargins());
  const auto both = PredictStereoRegion({a, b}, Eigen::Isometry3d::Identity(), c, NoMargins());
  ASSERT_TRUE(ra && rb && both);
  EXPECT_EQ(both->left, ra->left | rb->left);
}

TEST(PredictStereoRegion, NoRegionWhenNothingIsInFrontOrInView) {
  const StereoCalibration c = Calibration();
  const DetectionRegionOptions o;
  EXPECT_FALSE(PredictStereoRegion({}, Eigen::Isometry3d::Identity(), c, o)) << "no object";
  EXPECT_FALSE(PredictStereoRegion({BoxAhead(Eigen::Vector3d(0, -0.1, -2.0))},
                                   Eigen::Isometry3d::Identity(), c, o))
      << "behind the camera";
  EXPECT_FALSE(PredictStereoRegion({BoxAhead(Eigen::Vector3d(5.0, -0.1, 1.0))},
                                   Eigen::Isometry3d::Identity(), c, o))
      << "beside the view";
  // A camera moved 0.5 m to the right sees the box 0.5 m further left: the pose X_WC counts.
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation().x() = 0.5;
  const auto ahead = PredictStereoRegion({BoxAhead()}, Eigen::Isometry3d::Identity(), c, NoMargins());
  const auto moved = PredictStereoRegion({BoxAhead()}, X_WC, c, NoMargins());
  ASSERT_TRUE(ahead && moved);
  EXPECT_LT(moved->left.br().x, ahead->left.br().x - 100);
}

TEST(DetectionRegionOptions, ValidateNamesTheField) {
  DetectionRegionOptions o;
  o.full_frame_every = 0;
  try {
    o.Validate();
    FAIL() << "full_frame_every = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("full_frame_every"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nbv
