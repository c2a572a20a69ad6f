#include "nbv/core/pose6.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compare_matrices.h"

namespace nbv {
namespace {

using test::CompareMatrices;

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(Pose6, RotationIsRzRyRxOfTheAngles) {
  const Pose6 p{1.0, -2.0, 0.5, 0.3, -0.4, 2.0};
  const Eigen::Isometry3d X = p.ToIsometry();
  EXPECT_TRUE(CompareMatrices(X.linear(), Rz(2.0) * Ry(-0.4) * Rx(0.3), 1e-12));
  EXPECT_TRUE(CompareMatrices(X.translation(), Eigen::Vector3d(1.0, -2.0, 0.5), 0.0));
}

TEST(Pose6, FromIsometryInvertsToIsometry) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> a(-M_PI, M_PI), b(-1.5, 1.5), t(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const Pose6 p{t(rng), t(rng), t(rng), a(rng), b(rng), a(rng)};
    const Pose6 q = Pose6::FromIsometry(p.ToIsometry());
    EXPECT_TRUE(CompareMatrices(p.ToVector(), q.ToVector(), 1e-9)) << p.ToString();
  }
}

TEST(Pose6, GimbalLockStillReproducesTheRotation) {
  const Pose6 p{0, 0, 0, 0.7, M_PI / 2, -0.2};
  const Pose6 q = Pose6::FromIsometry(p.ToIsometry());
  EXPECT_TRUE(CompareMatrices(q.ToIsometry().linear(), p.ToIsometry().linear(), 1e-9));
  EXPECT_EQ(q.alpha, 0.0);
}

TEST(Pose6, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 0.0);
  EXPECT_NEAR(AngleDifference(3.1, -3.1), 6.2 - 2 * M_PI, 1e-12);
}

}  // namespace
}  // namespace nbv
