// The backend-free parts of the training phase: viewpoints, merging across views, labels.
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare_matrices.h"
#include "nbv/core/training.h"

namespace nbv {
namespace {

TEST(LookAt, OpticalAxisPointsAtTheTargetAndTheImageIsUpright) {
  const Eigen::Vector3d p(0.7, -0.4, 0.3), target(0.0, 0.1, 0.15);
  const Eigen::Isometry3d X_OC = LookAt(p, target);
  const Eigen::Matrix3d R = X_OC.linear();
  EXPECT_TRUE(test::CompareMatrices(R.transpose() * R, Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // The target lies on the optical axis, in front.
  const Eigen::Vector3d t_C = X_OC.inverse() * target;
  EXPECT_NEAR(t_C.x(), 0.0, 1e-12);
  EXPECT_NEAR(t_C.y(), 0.0, 1e-12);
  EXPECT_NEAR(t_C.z(), (target - p).norm(), 1e-12);
  // Image x is horizontal (no roll) and image y points down.
  EXPECT_NEAR(R.col(0).z(), 0.0, 1e-12);
  EXPECT_LT(R.col(1).z(), 0.0);
}

TEST(TrainingViewpoints, RingsAtEveryDistanceAndHeightLookingAtTheAxis) {
  TrainingOptions o;
  o.distances_m = {0.8, 1.2};
  o.heights_m = {0.1, 0.3};
  o.num_azimuths = 12;
  o.pitch_down_rad = 0.1;
  const std::vector<Eigen::Isometry3d> views = TrainingViewpoints(o);
  ASSERT_EQ(views.size(), 48u);
  EXPECT_EQ(o.num_views(), 48);
  for (size_t k = 0; k < views.size(); ++k) {
    const int d = static_cast<int>(k) / 24, h = (static_cast<int>(k) / 12) % 2, a = static_cast<int>(k) % 12;
    const Eigen::Vector3d p = views[k].translation();
    EXPECT_NEAR(std::hypot(p.x(), p.y()), o.distances_m[d], 1e-12);
    EXPECT_NEAR(p.z(), o.heights_m[h], 1e-12);
    // Sector centres: half a step (15 degrees) past 0.
    EXPECT_NEAR(std::atan2(p.y(), p.x()), std::remainder(2 * M_PI * (a + 0.5) / 12, 2 * M_PI), 1e-9);
    // The optical axis meets the object's z axis, pitched down by 0.1 rad.
    const Eigen::Vector3d z = views[k].linear().col(2);
    EXPECT_NEAR(std::asin(-z.z()), 0.1, 1e-12);
    EXPECT_NEAR(p.head<2>().normalized().dot(z.head<2>().normalized()), -1.0, 1e-12);
  }
}

// Each bin's view-table statistics come from the views that fall in it, so the views must
// fill the bins evenly and lie inside them, not on their edges (where rounding put a view of
// the old a_k = 2 pi k / 36 into one bin or the next: 6 of the default 36 bins had none).
TEST(TrainingViewpoints, EveryAzimuthBinOfTheGridHoldsItsShareOfTheViewsAtItsCentres) {
  for (const int per_bin : {1, 2, 3}) {
    TrainingOptions o;  // 3 rings, 36 bins
    o.num_azimuths = per_bin * o.view_table_grid.num_azimuth;
    for (const double first : {0.0, -M_PI}) {
      o.first_azimuth_rad = first;
      std::vector<int> views_in_bin(o.view_table_grid.num_bins(), 0);
      const double bin_width = 2 * M_PI / o.view_table_grid.num_azimuth;
      for (const Eigen::Isometry3d& X_OC : TrainingViewpoints(o)) {
        const Eigen::Vector3d p = X_OC.translation();
        const int bin = o.view_table_grid.BinOf(p);
        ++views_in_bin[bin];
        // The view's offset into its bin, in bin widths: (j + 1/2) / per_bin, well inside.
        const double az = std::atan2(p.y(), p.x()) + M_PI;
        const double offset = az / bin_width - o.view_table_grid.BinIndices(bin)[0];
        const double nearest = (std::floor(offset * per_bin) + 0.5) / per_bin;
        EXPECT_NEAR(offset, nearest, 1e-9) << per_bin << " views a bin, first " << first;
      }
      for (int b = 0; b < o.view_table_grid.num_bins(); ++b) {
        EXPECT_EQ(views_in_bin[b], per_bin * 3) << "bin " << b << ", " << per_bin
                                                << " azimuths a bin, first " << first;
      }
    }
  }
}

// Observations of `n` true points from `views` views, with position and descriptor noise.
std::vector<TrainingObservation> Observe(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<cv::Mat>& descriptors, int views,
                                         double sigma_m, double sigma_desc, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<TrainingObservation> obs;
  for (int v = 0; v < views; ++v) {
    for (size_t k = 0; k < points.size(); ++k) {
      TrainingObservation o;
      o.view = v;
      o.p_O = points[k] + sigma_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
      o.p_C = o.p_O;
      o.descriptor = descriptors[k].clone();
      for (int c = 0; c < o.descriptor.cols; ++c) {
        o.descriptor.at<float>(0, c) += static_cast<float>(sigma_desc * n(rng));
      }
      obs.push_back(o);
    }
  }
  return obs;
}

cv::Mat RandomDescriptor(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0f, 100.0f);  // pairs ~460 apart
  cv::Mat d(1, 128, CV_32F);
  for (int c = 0; c < 128; ++c) d.at<float>(0, c) = u(rng);
  return d;
}

TEST(MergeObservations, OneFeaturePerTruePointWithTheMeanPosition) {
  std::mt19937_64 rng(3);
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Mat> descriptors;
  for (int k = 0; k < 20; ++k) {
    points.emplace_back(0.03 * k, 0.0, 0.1);  // 3 cm apart: more than the merge distance
    descriptors.push_back(RandomDescriptor(rng));
  }
  TrainingOptions o;
  const auto obs = Observe(points, descriptors, 8, 0.001, 2.0, rng);
  const std::vector<MergedFeature> merged = MergeObservations(obs, o);
  ASSERT_EQ(merged.size(), points.size());
  for (size_t f = 0; f < merged.size(); ++f) {
    EXPECT_EQ(merged[f].observations.size(), 8u);
    // The mean of 8 observations of 1 mm noise: within 2 mm of the truth (5 sigma).
    EXPECT_LT((merged[f].p_O - points[f]).norm(), 0.002);
    // The merged descriptor is the mean of its observations' descriptors.
    cv::Mat mean = cv::Mat::zeros(1, 128, CV_32F);
    for (int i : merged[f].observations) mean += obs[i].descriptor;
    mean /= 8.0;
    EXPECT_LT(cv::norm(mean, merged[f].descriptor, cv::NORM_INF), 1e-3);
    std::set<int> views;
    for (int i : merged[f].observations) views.insert(obs[i].view);
    EXPECT_EQ(views.size(), 8u) << "one observation per view";
  }
}

TEST(MergeObservations, DifferentDescriptorsAtOnePlaceStayApart) {
  std::mt19937_64 rng(4);
  // Two features at (almost) the same point, e.g. SIFT's two orientations of one blob.
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0.2}, {0.001, 0, 0.2}};
  const std::vector<cv::Mat> descriptors = {RandomDescriptor(rng), RandomDescriptor(rng)};
  ASSERT_GT(cv::norm(descriptors[0], descriptors[1]), 300.0);
  const auto merged = MergeObservations(Observe(points, descriptors, 5, 0.0005, 1.0, rng),
                                        TrainingOptions{});
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].observations.size(), 5u);
  EXPECT_EQ(merged[1].observations.size(), 5u);
}

TEST(MergeObservations, FeaturesSeenTooRarelyAreDropped) {
  std::mt19937_64 rng(5);
  TrainingObservation once;
  once.view = 0;
  once.p_O = Eigen::Vector3d(0.5, 0.5, 0.5);
  once.descriptor = RandomDescriptor(rng);
  std::vector<TrainingObservation> obs = Observe({{0, 0, 0}}, {RandomDescriptor(rng)}, 3, 0.001, 1.0, rng);
  once.view = 2;
  obs.push_back(once);
  TrainingOptions o;
  o.min_views_per_feature = 2;
  EXPECT_EQ(MergeObservations(obs, o).size(), 1u);
  o.min_views_per_feature = 1;
  EXPECT_EQ(MergeObservations(obs, o).size(), 2u);
  o.min_views_per_feature = 4;
  EXPECT_EQ(MergeObservations(obs, o).size(), 0u);
}

TEST(BoxFaceLabel, NearestSideOfTheBox) {
  const Eigen::Vector3d size(0.3, 0.2, 0.4);
  EXPECT_EQ(BoxFaceLabel({0.15, 0.0, 0.2}, size), 0);
  EXPECT_EQ(BoxFaceLabel({-0.149, 0.01, 0.1}, size), 1);
  EXPECT_EQ(BoxFaceLabel({0.0, 0.1, 0.3}, size), 2);
  EXPECT_EQ(BoxFaceLabel({0.05, -0.1, 0.3}, size), 3);
  EXPECT_EQ(BoxFaceLabel({0.0, 0.0, 0.4}, size), 4);
  EXPECT_EQ(BoxFaceLabel({0.0, 0.0, 0.001}, size), 5);
}

TEST(TrainingOptions, ValidateNamesTheField) {
  TrainingOptions o;
  o.distances_m = {1.0, -0.5};
  try {
    o.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distances_m"), std::string::npos) << e.what();
  }
  TrainingOptions a;
  a.num_azimuths = 0;
  EXPECT_THROW(a.Validate(), std::invalid_argument);
  TrainingOptions m;
  m.merge_distance_m = 0;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  TrainingOptions f;
  f.features.ratio = 2.0;
  try {
    f.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ratio"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nbv
