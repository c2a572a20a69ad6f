#include "nbv/core/pose_algebra.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compare_matrices.h"

namespace nbv {
namespace {

using test::CompareMatrices;

constexpr double kTight = 1e-12;  // a few roundings of O(1) numbers
constexpr double kLoose = 1e-9;   // through Euler angles, acos/asin-like losses

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

// exp(Hat(w)) by its power series, independent of Rodrigues' formula and of Eigen's
// AngleAxis (|w| <= pi: 40 terms leave < 1e-20).
Eigen::Matrix3d SeriesExp(const Eigen::Vector3d& w) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * Hat(w) / k;
    sum += term;
  }
  return sum;
}

Eigen::Vector3d RandomRotationVector(std::mt19937_64& rng, double max_angle) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, max_angle);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return u(rng) * axis;
}

Eigen::Isometry3d RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> t(-2.0, 2.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = SeriesExp(RandomRotationVector(rng, M_PI));
  X.translation() = Eigen::Vector3d(t(rng), t(rng), t(rng));
  return X;
}

TEST(PoseAlgebra, ExpSo3IsTheMatrixExponentialOfTheHatMatrix) {
  // Wrong Rodrigues terms or a transposed rotation would differ from the power series.
  std::mt19937_64 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d w = RandomRotationVector(rng, M_PI);
    EXPECT_TRUE(CompareMatrices(ExpSo3(w), SeriesExp(w), kTight)) << w.transpose();
  }
  EXPECT_TRUE(CompareMatrices(ExpSo3(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity(), 0.0));
}

TEST(PoseAlgebra, LogSo3InvertsExpSo3FromTinyAnglesToNearlyPi) {
  std::mt19937_64 rng(2);
  for (double max_angle : {1e-9, 1e-4, 1.0, M_PI - 1e-3}) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d w = RandomRotationVector(rng, max_angle);
      EXPECT_TRUE(CompareMatrices(LogSo3(SeriesExp(w)), w, 1e-11))
          << "angle " << w.norm();
    }
  }
  // Near pi the axis is still recovered (up to the sign at exactly pi).
  const Eigen::Vector3d w = (M_PI - 1e-7) * Eigen::Vector3d(1, 2, 3).normalized();
  EXPECT_TRUE(CompareMatrices(LogSo3(ExpSo3(w)), w, 1e-8));
}

TEST(PoseAlgebra, ExpSo3OfLogSo3IsTheRotation) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix3d R = RandomPose(rng).linear();
    EXPECT_LE(LogSo3(R).norm(), M_PI + kTight);
    EXPECT_TRUE(CompareMatrices(ExpSo3(LogSo3(R)), R, kTight));
  }
}

TEST(PoseAlgebra, SmallAngleLimitIsIdentityPlusHat) {
  // First order: Exp(w) = I + Hat(w) + O(|w|^2); a wrong sign or factor shows at 1e-6.
  const Eigen::Vector3d w(1e-6, -2e-6, 3e-6);
  EXPECT_TRUE(CompareMatrices(ExpSo3(w), Eigen::Matrix3d::Identity() + Hat(w), 1e-11));
  EXPECT_TRUE(CompareMatrices(LogSo3(Eigen::Matrix3d::Identity() + Hat(w)), w, 1e-11));
}

TEST(PoseAlgebra, PlusIsALeftPerturbationInTheWorldFrame) {
  // Finite difference: d/de (X (+) e e_k) at 0 is (e_k, 0) for translations and
  // Hat(e_k) R for rotations (left, in W). A right perturbation would give R Hat(e_k).
  std::mt19937_64 rng(4);
  const Eigen::Isometry3d X = RandomPose(rng);
  const double e = 1e-7;
  for (int k = 0; k < 6; ++k) {
    const Vector6d tau = e * Vector6d::Unit(k);
    const Eigen::Isometry3d Y = PosePlus(X, tau);
    const Eigen::Vector3d dt = (Y.translation() - X.translation()) / e;
    const Eigen::Matrix3d dR = (Y.linear() - X.linear()) / e;
    if (k < 3) {
      EXPECT_TRUE(CompareMatrices(dt, Eigen::Vector3d::Unit(k), 1e-8));
      EXPECT_TRUE(CompareMatrices(dR, Eigen::Matrix3d::Zero(), 0.0));
    } else {
      EXPECT_TRUE(CompareMatrices(dt, Eigen::Vector3d::Zero(), 0.0));
      EXPECT_TRUE(CompareMatrices(dR, Hat(Eigen::Vector3d::Unit(k - 3)) * X.linear(), 1e-6));
    }
  }
}

TEST(PoseAlgebra, MinusUndoesPlusAndPlusUndoesMinus) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Isometry3d X = RandomPose(rng), Y = RandomPose(rng);
    Vector6d tau;
    tau.head<3>() = Eigen::Vector3d(n(rng), n(rng), n(rng));
    tau.tail<3>() = RandomRotationVector(rng, M_PI - 1e-3);
    EXPECT_TRUE(CompareMatrices(PoseMinus(PosePlus(X, tau), X), tau, 1e-10));
    const Eigen::Isometry3d Z = PosePlus(X, PoseMinus(Y, X));
    EXPECT_TRUE(CompareMatrices(Z.matrix(), Y.matrix(), 1e-10));
    EXPECT_TRUE(CompareMatrices(PoseMinus(X, Y), -PoseMinus(Y, X), 1e-10));
  }
}

TEST(PoseAlgebra, YawStepIsTheEulerGammaIncrementForEveryAttitude) {
  // The configs' gamma sigma is a rotation about W's z (pose_algebra.h): theta_z exactly.
  const Pose6 X{0.1, -0.2, 0.3, 0.4, -0.7, 3.0};
  Pose6 Y = X;
  Y.gamma += 0.3;  // wraps across pi
  Vector6d expected = Vector6d::Zero();
  expected[5] = 0.3;
  EXPECT_TRUE(CompareMatrices(PoseMinus(Y, X), expected, kLoose));
  EXPECT_TRUE(CompareMatrices(PosePlus(X, expected).ToIsometry().matrix(),
                              Y.ToIsometry().matrix(), kLoose));
}

TEST(PoseAlgebra, MeanAcrossTheYawCutIsTheMidpoint) {
  // Two yaws either side of +-pi with equal weights: mean yaw pi, translation the mean, and
  // the covariance of the residuals (+-0.1 rad, -+1 m).
  const std::vector<Pose6> poses{{1, 0, 0, 0, 0, M_PI - 0.1}, {3, 0, 0, 0, 0, -M_PI + 0.1}};
  const Pose6 mean = PoseMean(poses, {1.0, 1.0});
  EXPECT_NEAR(mean.x, 2.0, kTight);
  EXPECT_NEAR(std::abs(mean.gamma), M_PI, kLoose);
  const Matrix6d cov = PoseResidualCovariance(poses, {0.5, 0.5}, mean);
  EXPECT_NEAR(cov(0, 0), 1.0, kTight);
  EXPECT_NEAR(cov(5, 5), 0.01, kLoose);
  EXPECT_NEAR(cov(0, 5), 0.1, kLoose);
  EXPECT_NEAR(cov(3, 3) + cov(4, 4), 0.0, kLoose);
}

TEST(PoseAlgebra, MeanIsTheWeightedKarcherMean) {
  // The Karcher mean's defining property: the weighted residuals sum to zero; checked for a
  // spread (0.5 rad) cluster about an attitude near gimbal lock, with uneven weights.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  const Eigen::Isometry3d centre = Pose6{0.5, 0.2, -0.1, 0.3, 1.4, -2.0}.ToIsometry();
  std::vector<Pose6> poses;
  std::vector<double> weights;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (int k = 0; k < 200; ++k) {
    Vector6d tau;
    tau.head<3>() = 0.1 * RandomRotationVector(rng, 1.0);
    tau.tail<3>() = RandomRotationVector(rng, 0.5);
    poses.push_back(Pose6::FromIsometry(PosePlus(centre, tau)));
    weights.push_back(u(rng));
    t += weights.back() * poses.back().ToIsometry().translation();
    sum += weights.back();
  }
  const Pose6 mean = PoseMean(poses, weights);
  Vector6d residual = Vector6d::Zero();
  for (size_t k = 0; k < poses.size(); ++k) residual += weights[k] * PoseMinus(poses[k], mean);
  EXPECT_TRUE(CompareMatrices(residual / sum, Vector6d::Zero(), 1e-10));
  EXPECT_TRUE(CompareMatrices(mean.ToIsometry().translation(), t / sum, kTight));
  // The covariance is that of those residuals: its trace is their mean squared norm.
  const Matrix6d cov = PoseResidualCovariance(poses, weights, mean);
  double msq = 0.0;
  for (size_t k = 0; k < poses.size(); ++k) msq += weights[k] * PoseMinus(poses[k], mean).squaredNorm();
  EXPECT_NEAR(cov.trace(), msq / sum, 1e-12);
  EXPECT_TRUE(CompareMatrices(cov, cov.transpose(), 1e-15));
}

}  // namespace
}  // namespace nbv
