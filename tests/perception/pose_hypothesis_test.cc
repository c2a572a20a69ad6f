#include "nbv/core/pose_hypothesis.h"

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare_matrices.h"

namespace nbv {
namespace {

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Eigen::Isometry3d MakePose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Points on the surface of a 0.3 x 0.3 x 0.4 box, object frame at the bottom-face centre.
std::vector<Eigen::Vector3d> BoxPoints(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.15, 0.15), h(0.0, 0.4);
  std::uniform_int_distribution<int> face(0, 3);
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) {
    const int f = face(rng);
    const double s = u(rng), z = h(rng);
    if (f == 0) p.emplace_back(0.15, s, z);
    if (f == 1) p.emplace_back(-0.15, s, z);
    if (f == 2) p.emplace_back(s, 0.15, z);
    if (f == 3) p.emplace_back(s, -0.15, z);
  }
  return p;
}

TEST(FitRigidTransform, RecoversAnExactTransform) {
  std::mt19937_64 rng(1);
  const Eigen::Isometry3d X_CO = MakePose(0.1, -0.05, 1.2, 0.3, -0.2, 1.1);
  std::vector<PointCorrespondence> c;
  std::vector<int> all;
  for (const Eigen::Vector3d& p : BoxPoints(10, rng)) {
    all.push_back(static_cast<int>(c.size()));
    c.push_back({p, X_CO * p});
  }
  const Eigen::Isometry3d fit = FitRigidTransform(c, all);
  EXPECT_TRUE(test::CompareMatrices(fit.matrix(), X_CO.matrix(), 1e-9));
}

TEST(EstimatePoseHypotheses, FindsThePoseAmongOutliers) {
  std::mt19937_64 world(2);
  const Eigen::Isometry3d X_CO = MakePose(-0.1, 0.05, 1.0, 0.1, 0.2, -2.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> anywhere(-0.5, 0.5);
  std::vector<PointCorrespondence> c;
  std::set<int> truth;
  for (const Eigen::Vector3d& p : BoxPoints(60, world)) {
    truth.insert(static_cast<int>(c.size()));
    c.push_back({p, X_CO * p + Eigen::Vector3d(noise(world), noise(world), noise(world))});
  }
  // 40 % wrong matches: model points paired with unrelated measured points.
  for (const Eigen::Vector3d& p : BoxPoints(40, world)) {
    c.push_back({p, Eigen::Vector3d(anywhere(world), anywhere(world), 1.0 + anywhere(world))});
  }
  std::shuffle(c.begin(), c.end(), world);  // (truth indices no longer hold; recount below)
  truth.clear();
  for (size_t k = 0; k < c.size(); ++k) {
    if ((X_CO * c[k].p_O - c[k].p_C).norm() < 0.01) truth.insert(static_cast<int>(k));
  }
  std::mt19937_64 rng(7);
  const std::vector<PoseHypothesis> h = EstimatePoseHypotheses(c, PoseRansacOptions{}, rng);
  ASSERT_FALSE(h.empty());
  // 2 mm noise on 60 points: the fit is good to about a millimetre.
  EXPECT_LT((h[0].X_CO.translation() - X_CO.translation()).norm(), 0.003);
  EXPECT_LT(AngleBetween(h[0].X_CO, X_CO), 0.01);
  const std::set<int> found(h[0].inliers.begin(), h[0].inliers.end());
  for (int k : truth) EXPECT_TRUE(found.count(k)) << "true correspondence " << k << " missed";
  EXPECT_LT(h[0].rms_error_m, 0.005);
}

TEST(EstimatePoseHypotheses, SeparatesTwoConsistentGroups) {
  // Two identical faces seen at once, matched to one model face: two rigid explanations
  // (the box set's shared faces give exactly this).
  std::mt19937_64 world(3);
  const Eigen::Isometry3d X_a = MakePose(0.0, 0.0, 1.0, 0.0, 0.0, 0.5);
  const Eigen::Isometry3d X_b = MakePose(0.2, 0.1, 1.3, 0.0, 0.3, -1.0);
  std::vector<PointCorrespondence> c;
  for (const Eigen::Vector3d& p : BoxPoints(30, world)) c.push_back({p, X_a * p});
  for (const Eigen::Vector3d& p : BoxPoints(20, world)) c.push_back({p, X_b * p});
  std::mt19937_64 rng(11);
  const std::vector<PoseHypothesis> h = EstimatePoseHypotheses(c, PoseRansacOptions{}, rng);
  ASSERT_GE(h.size(), 2u);
  EXPECT_TRUE(test::CompareMatrices(h[0].X_CO.matrix(), X_a.matrix(), 1e-6));
  EXPECT_TRUE(test::CompareMatrices(h[1].X_CO.matrix(), X_b.matrix(), 1e-6));
  EXPECT_EQ(h[0].inliers.size(), 30u);
  EXPECT_EQ(h[1].inliers.size(), 20u);
}

TEST(EstimatePoseHypotheses, SameSeedSameHypotheses) {
  std::mt19937_64 world(4);
  const Eigen::Isometry3d X_CO = MakePose(0.0, 0.1, 0.9, 0.0, 0.1, 0.2);
  std::normal_distribution<double> noise(0.0, 0.004);
  std::vector<PointCorrespondence> c;
  for (const Eigen::Vector3d& p : BoxPoints(40, world)) {
    c.push_back({p, X_CO * p + Eigen::Vector3d(noise(world), noise(world), noise(world))});
  }
  for (const Eigen::Vector3d& p : BoxPoints(40, world)) c.push_back({p, p});
  std::mt19937_64 r1(99), r2(99);
  const auto a = EstimatePoseHypotheses(c, PoseRansacOptions{}, r1);
  const auto b = EstimatePoseHypotheses(c, PoseRansacOptions{}, r2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].X_CO.matrix(), b[k].X_CO.matrix());
    EXPECT_EQ(a[k].inliers, b[k].inliers);
  }
}

TEST(EstimatePoseHypotheses, NothingFromTooFewOrCollinearPoints) {
  std::mt19937_64 rng(5);
  std::vector<PointCorrespondence> few = {{{0, 0, 0}, {0, 0, 1}}, {{0.1, 0, 0}, {0.1, 0, 1}}};
  EXPECT_TRUE(EstimatePoseHypotheses(few, PoseRansacOptions{}, rng).empty());
  std::vector<PointCorrespondence> line;
  for (int k = 0; k < 20; ++k) line.push_back({{0.01 * k, 0, 0}, {0.01 * k, 0, 1}});
  EXPECT_TRUE(EstimatePoseHypotheses(line, PoseRansacOptions{}, rng).empty())
      << "a line of points does not fix a rotation about it";
}

TEST(PoseRansacOptions, ValidateNamesTheField) {
  PoseRansacOptions o;
  o.min_inliers = 2;
  try {
    o.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_inliers"), std::string::npos) << e.what();
  }
  PoseRansacOptions t;
  t.inlier_threshold_m = -1;
  std::mt19937_64 rng(1);
  EXPECT_THROW(EstimatePoseHypotheses({}, t, rng), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
