// The evidence exponent of a frame (EvidenceWeightOptions): kappa against the closed form
// of an isotropic common-mode error, nu against hand-computed view changes.
#include "nbv/core/evidence_weight.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace nbv {
namespace {

// n points with isotropic variance v and a common translation error s: the information
// n / v per axis becomes 1 / (v / n + s^2), so kappa = 1 / (1 + s^2 n / v).
TEST(EvidenceWeight, CommonModeExponentMatchesTheIsotropicClosedForm) {
  const double v = 25e-6, s = 0.003;
  for (int n : {1, 10, 200}) {
    const std::vector<Eigen::Matrix3d> covs(n, v * Eigen::Matrix3d::Identity());
    const double expected = 1.0 / (1.0 + s * s * n / v);
    EXPECT_NEAR(CommonModeExponent(covs, 0.0, s), expected, 1e-12) << n << " points";
  }
  // The model point variance is part of each point's covariance: v = 16e-6 + 9e-6.
  const std::vector<Eigen::Matrix3d> covs(200, 16e-6 * Eigen::Matrix3d::Identity());
  EXPECT_NEAR(CommonModeExponent(covs, 9e-6, s), 1.0 / (1.0 + s * s * 200 / v), 1e-12);
}

// Anisotropic points (stereo: depth much worse than lateral): per axis the closed form,
// kappa the ratio of the traces.
TEST(EvidenceWeight, CommonModeExponentIsTheTraceRatioPerAxis) {
  const Eigen::Vector3d v(1e-6, 2e-6, 64e-6);
  const double s = 0.002;
  const int n = 50;
  const std::vector<Eigen::Matrix3d> covs(n, Eigen::Matrix3d(v.asDiagonal()));
  double num = 0.0, den = 0.0;
  for (int k = 0; k < 3; ++k) {
    num += 1.0 / (v[k] / n + s * s);
    den += n / v[k];
  }
  EXPECT_NEAR(CommonModeExponent(covs, 0.0, s), num / den, 1e-12);
}

TEST(EvidenceWeight, NoPointsOrASingularInformationAreHandled) {
  EXPECT_EQ(CommonModeExponent({}, 0.0, 0.003), 1.0);
  // Information along one axis only (I singular): still the closed form on that axis.
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info(0, 0) = 1e6;
  EXPECT_NEAR(CommonModeExponentFromInformation(info, 0.001), 1.0 / (1.0 + 1e-6 * 1e6), 1e-12);
  // A covariance that is not positive definite contributes nothing.
  EXPECT_EQ(CommonModeExponent({-Eigen::Matrix3d::Identity()}, 0.0, 0.003), 1.0);
}

// The frame's information is the sum of the points' inverse covariances (the model point
// variance added to each), skipping one that is not positive definite; the exponent from it
// is the exponent from the covariances.
TEST(EvidenceWeight, FrameTranslationInformationIsTheSumOfThePointsInverses) {
  const Eigen::Matrix3d a = Eigen::Vector3d(1e-6, 4e-6, 16e-6).asDiagonal();
  Eigen::Matrix3d b;
  b << 2e-6, 1e-6, 0, 1e-6, 2e-6, 0, 0, 0, 9e-6;
  const double m = 1e-6;
  const Eigen::Matrix3d info =
      FrameTranslationInformation({a, -Eigen::Matrix3d::Identity(), b}, m);
  // By hand: diag(1/2, 1/5, 1/17) e6 for a; b + m I = [[3, 1, 0], [1, 3, 0], [0, 0, 10]] e-6,
  // whose inverse is [[3, -1, 0], [-1, 3, 0], [0, 0, 0.8]] / 8 e6.
  Eigen::Matrix3d expected;
  expected << 0.5 + 3.0 / 8, -1.0 / 8, 0, -1.0 / 8, 0.2 + 3.0 / 8, 0, 0, 0, 1.0 / 17 + 0.1;
  expected *= 1e6;
  EXPECT_LT((info - expected).norm(), 1e-6 * expected.norm()) << info;
  EXPECT_EQ(CommonModeExponentFromInformation(info, 0.002),
            CommonModeExponent({a, -Eigen::Matrix3d::Identity(), b}, m, 0.002));
}

Eigen::Isometry3d CameraAround(double azimuth, double range) {
  // A camera on a circle round the object, looking at it (optical z towards O).
  const Eigen::Vector3d p(range * std::cos(azimuth), range * std::sin(azimuth), 0.0);
  const Eigen::Vector3d z = -p.normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();
  X_OC.linear() = R;
  X_OC.translation() = p;
  return X_OC.inverse();  // X_CO
}

TEST(EvidenceWeight, ViewNoveltyCountsAngleAndTime) {
  EvidenceWeightOptions o;
  o.view_correlation_angle_rad = 0.2;
  o.view_correlation_time_s = 10.0;
  const Eigen::Isometry3d before = CameraAround(0.0, 1.0);
  EXPECT_EQ(ViewNovelty(before, 0.0, std::nullopt, 0.0, o), 1.0);  // the first frame
  // Unchanged view: time only.
  EXPECT_NEAR(ViewNovelty(before, 1.0, before, 0.0, o), 0.1, 1e-12);
  // 0.05 rad round the object in no time: the camera turns 0.05 rad and moves 0.05 of
  // its range along a chord of 2 sin(0.025).
  EXPECT_NEAR(ViewNovelty(CameraAround(0.05, 1.0), 2.0, before, 2.0, o), 0.05 / 0.2, 1e-9);
  // Both together, and the cap.
  EXPECT_NEAR(ViewNovelty(CameraAround(0.05, 1.0), 3.0, before, 2.0, o), 0.25 + 0.1, 1e-9);
  EXPECT_EQ(ViewNovelty(CameraAround(1.0, 1.0), 0.0, before, 0.0, o), 1.0);
  // Moving straight away by 10% of the range: no rotation, relative translation 0.1.
  EXPECT_NEAR(ViewNovelty(CameraAround(0.0, 1.1), 0.0, before, 0.0, o), (0.1 / 1.1) / 0.2, 1e-9);
}

TEST(EvidenceWeight, OptionsAreValidated) {
  EvidenceWeightOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.frame_position_sigma_m = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = EvidenceWeightOptions{};
  o.view_correlation_time_s = std::nan("");
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
