#include "nbv/core/synthetic_world.h"

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "compare_matrices.h"
#include "nbv/core/action_space.h"
#include "nbv/core/pose6.h"

namespace nbv {
namespace {

Eigen::Isometry3d CameraOnRing(double angle, double radius = 1.0) {
  return RingBasePose(angle, radius) * DefaultRingCameraMount();
}

TEST(SyntheticWorld, PaperBoxesShareThreeFacesExactly) {
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 10);
  ASSERT_EQ(w.num_models(), 4);
  for (int i = 1; i < 4; ++i) {
    const auto& a = w.model(0).features;
    const auto& b = w.model(i).features;
    ASSERT_EQ(a.size(), 40u);
    ASSERT_EQ(b.size(), 40u);
    for (int f = 0; f < 30; ++f) {  // +x, +y, -x faces
      EXPECT_EQ(a[f].identity, b[f].identity);
      EXPECT_EQ(a[f].p_O, b[f].p_O);
    }
    for (int f = 30; f < 40; ++f) {  // the -y face
      EXPECT_NE(a[f].identity, b[f].identity);
      EXPECT_TRUE(test::CompareMatrices(b[f].normal_O, Eigen::Vector3d(0, -1, 0), 0.0));
    }
  }
  EXPECT_EQ(cv::norm(w.Descriptor(5), w.Descriptor(5), cv::NORM_L2), 0.0);
  EXPECT_GT(cv::norm(w.Descriptor(5), w.Descriptor(6), cv::NORM_L2), 8.0);
  EXPECT_NEAR(w.model(2).prior, 0.25, 0.0);
  ASSERT_TRUE(w.model(2).distinguishing_normal_O.has_value());
  // Points lie on the box surface: |x| or |y| at the half width, z within the height.
  for (const SyntheticFeature& f : w.model(3).features) {
    EXPECT_NEAR(std::max(std::abs(f.p_O.x()), std::abs(f.p_O.y())), 0.15, 1e-12);
    EXPECT_GE(f.p_O.z(), 0.0);
    EXPECT_LE(f.p_O.z(), 0.3);
  }
}

TEST(SyntheticWorld, SelfOcclusionShowsOnlyFacesTowardsTheCamera) {
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 10);
  // Camera on the +x axis looking at the box: only the +x face (features 0-9) is visible.
  const Eigen::Isometry3d X_CO = CameraOnRing(0.0).inverse();
  for (int f = 0; f < 40; ++f) EXPECT_EQ(w.IsVisible(0, f, X_CO), f < 10) << "feature " << f;
  // At 45 deg the +x and +y faces are visible.
  const Eigen::Isometry3d X_CO45 = CameraOnRing(M_PI / 4).inverse();
  for (int f = 0; f < 40; ++f) EXPECT_EQ(w.IsVisible(0, f, X_CO45), f < 20) << "feature " << f;
}

TEST(SyntheticWorld, FrustumCutsFeaturesOutsideTheImage) {
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 30);
  // Object shifted sideways so that it straddles the image's right edge.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.0, -0.62, 0.0);
  const Eigen::Isometry3d X_WC = CameraOnRing(0.0);
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  const StereoCalibration& c = w.options().camera;
  int visible = 0, facing_but_outside = 0;
  for (int f = 0; f < 30; ++f) {
    const Eigen::Vector3d p = X_CO * w.model(0).features[f].p_O;
    const double u = c.fx() * p.x() / p.z() + c.cx();
    const bool inside = u >= 2.0 && u <= c.size.width - 3.0;
    EXPECT_EQ(w.IsVisible(0, f, X_CO), inside) << "feature " << f << " u = " << u;
    visible += inside;
    facing_but_outside += !inside;
  }
  EXPECT_GT(visible, 3);
  EXPECT_GT(facing_but_outside, 3);
}

TEST(SyntheticWorld, ObservationsHaveTheStatedNoiseDropoutAndOutliers) {
  SyntheticWorldOptions o;
  o.num_outliers = 4;
  o.detect_probability = 0.7;
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(o, 30);
  const Eigen::Isometry3d X_WO = Pose6{0.01, 0.02, 0.0, 0.0, 0.0, 0.2}.ToIsometry();
  const Eigen::Isometry3d X_WC = CameraOnRing(0.9);  // 40 deg off the +x face: two faces
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  int num_visible = 0;
  for (int f = 0; f < 120; ++f) num_visible += w.IsVisible(1, f, X_CO);
  ASSERT_GT(num_visible, 30);
  std::mt19937_64 rng(1);
  double chi2 = 0.0, detected = 0.0;
  int n_points = 0;
  const int frames = 300;
  for (int k = 0; k < frames; ++k) {
    SyntheticObservationTruth truth;
    const Measurement m = w.Observe(1, X_WO, X_WC, 0.0, rng, &truth);
    ASSERT_EQ(m.descriptors.rows, static_cast<int>(m.features.size()));
    ASSERT_EQ(m.descriptors.type(), CV_32F);
    int outliers = 0;
    for (size_t i = 0; i < m.features.size(); ++i) {
      const int f = truth.model_feature[i];
      if (f < 0) {
        ++outliers;
        continue;
      }
      ASSERT_TRUE(w.IsVisible(1, f, X_CO));
      const Eigen::Vector3d r = m.features[i].p_C - X_CO * w.model(1).features[f].p_O;
      // Linearised covariance: chi2 of the residual averages 3.
      chi2 += r.dot(m.features[i].cov_C.inverse() * r);
      ++n_points;
      const double own = cv::norm(m.descriptors.row(static_cast<int>(i)),
                                  w.Descriptor(w.model(1).features[f].identity), cv::NORM_L2);
      EXPECT_LT(own, 0.25 * std::sqrt(128.0));
    }
    EXPECT_EQ(outliers, 4);
    detected += static_cast<double>(m.features.size() - outliers);
  }
  EXPECT_NEAR(chi2 / n_points, 3.0, 0.15);
  EXPECT_NEAR(detected / (frames * num_visible), 0.7, 0.01);
}

TEST(SyntheticWorld, SameSeedSameMeasurement) {
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 10);
  std::mt19937_64 a(3), b(3);
  const Measurement ma = w.Observe(2, Eigen::Isometry3d::Identity(), CameraOnRing(1.0), 0, a);
  const Measurement mb = w.Observe(2, Eigen::Isometry3d::Identity(), CameraOnRing(1.0), 0, b);
  ASSERT_EQ(ma.features.size(), mb.features.size());
  for (size_t i = 0; i < ma.features.size(); ++i) EXPECT_EQ(ma.features[i].p_C, mb.features[i].p_C);
  EXPECT_EQ(cv::norm(ma.descriptors, mb.descriptors, cv::NORM_INF), 0.0);
}

TEST(SyntheticWorld, DatabaseViewTablesMatchTheGeneratorsVisibility) {
  const SyntheticWorld w = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 10);
  ViewTableGrid g;
  g.num_azimuth = 12;
  g.num_elevation = 3;
  g.num_distance = 1;
  g.min_distance_m = 0.5;
  g.max_distance_m = 1.5;
  const ModelDatabase db = w.BuildDatabase(g, 1);
  ASSERT_NO_THROW(db.Validate());
  EXPECT_NO_THROW(db.CheckBuiltFrom(w.ToModelSet()));
  for (int f = 0; f < 40; ++f) {
    EXPECT_EQ(db.model(0).labels[f], w.model(0).features[f].identity);
  }
  // A camera at a bin centre looking at the box centre: the table's P_d is the generator's.
  for (int bin : {0, 7, 17, 30}) {
    const Eigen::Isometry3d X_CO =
        LookAt(g.BinCenter(bin), Eigen::Vector3d(0, 0, 0.15)).inverse();
    for (int f = 0; f < 40; ++f) {
      EXPECT_NEAR(db.model(3).view_table.DetectProbability(bin, f), w.DetectProbability(3, f, X_CO),
                  1e-6)
          << "bin " << bin << " feature " << f;
    }
  }
}

TEST(SyntheticWorld, BadOptionsThrow) {
  SyntheticWorldOptions o;
  o.detect_probability = 1.2;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = SyntheticWorldOptions{};
  o.camera.baseline_m = 0.0;
  EXPECT_THROW(SyntheticWorld::PaperBoxes(o), std::invalid_argument);
  EXPECT_THROW(SyntheticWorld::SharedFaceBoxes(0, SyntheticWorldOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
