#include "nbv/core/view_table.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "compare_matrices.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

ViewTableGrid SmallGrid() {
  ViewTableGrid g;
  g.num_azimuth = 8;
  g.num_elevation = 3;
  g.min_elevation_rad = -0.6;
  g.max_elevation_rad = 0.6;
  g.num_distance = 2;
  g.min_distance_m = 0.5;
  g.max_distance_m = 2.5;
  return g;
}

// X_CO for a camera at p_OC looking at O's origin.
Eigen::Isometry3d CameraAt(const Eigen::Vector3d& p_OC) {
  return LookAt(p_OC, Eigen::Vector3d::Zero()).inverse();
}

TEST(ViewTableGrid, BinsByAzimuthElevationAndDistanceOfTheCamera) {
  const ViewTableGrid g = SmallGrid();
  // Azimuth 10 deg (bin 4 of 8 over [-pi, pi)), elevation 0 (middle), distance 1 (first).
  const Eigen::Vector3d p(std::cos(0.17), std::sin(0.17), 0.0);
  const int bin = g.BinOf(p);
  EXPECT_EQ(g.BinIndices(bin), Eigen::Vector3i(4, 1, 0));
  EXPECT_EQ(g.BinOfRelativePose(CameraAt(p)), bin);
  // A bin's centre falls in that bin; positions outside the ranges clamp to the edge.
  for (int b = 0; b < g.num_bins(); ++b) EXPECT_EQ(g.BinOf(g.BinCenter(b)), b);
  EXPECT_EQ(g.BinIndices(g.BinOf(Eigen::Vector3d(0.01, 0, 9.0)))[1], 2);
  EXPECT_EQ(g.BinIndices(g.BinOf(Eigen::Vector3d(30.0, 0, 0)))[2], 1);
}

TEST(ViewTableGrid, InvalidGridThrowsNamingTheField) {
  ViewTableGrid g = SmallGrid();
  g.num_azimuth = 0;
  EXPECT_THROW(g.Validate(), std::invalid_argument);
  g = SmallGrid();
  g.max_distance_m = 0.1;
  try {
    g.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_distance_m"), std::string::npos) << e.what();
  }
}

TEST(ViewTableBuilder, DetectionProbabilityAndNoiseFromObservations) {
  const ViewTableGrid g = SmallGrid();
  ViewTableBuilder builder(g, 3);
  const Eigen::Isometry3d X_CO = CameraAt(Eigen::Vector3d(1.0, 0.1, 0.0));
  // 4 views: feature 0 seen in all with residual +-1 cm along z, feature 1 in one, 2 never.
  for (int k = 0; k < 4; ++k) {
    std::vector<ViewTableBuilder::Detection> det;
    det.push_back({0, Eigen::Vector3d(0, 0, k % 2 ? 0.01 : -0.01), true});
    if (k == 0) det.push_back({1, Eigen::Vector3d(0.002, 0, 0), true});
    builder.AddObservation(X_CO, det);
  }
  const ViewTable t = builder.Build();
  const int bin = g.BinOfRelativePose(X_CO);
  EXPECT_FLOAT_EQ(t.DetectProbability(bin, 0), 1.0f);
  EXPECT_FLOAT_EQ(t.DetectProbability(bin, 1), 0.25f);
  EXPECT_FLOAT_EQ(t.DetectProbability(bin, 2), 0.0f);
  ASSERT_EQ(t.Entries(bin).size(), 2u);
  EXPECT_TRUE(test::CompareMatrices(t.Entries(bin)[0].sigma_C, Eigen::Vector3f(0, 0, 0.01f), 1e-7));
  EXPECT_TRUE(test::CompareMatrices(t.Entries(bin)[1].sigma_C, Eigen::Vector3f(0.002f, 0, 0), 1e-7));
  // Every other bin was never trained: it takes this bin's statistics (the nearest).
  for (int b = 0; b < g.num_bins(); ++b) EXPECT_FLOAT_EQ(t.DetectProbability(b, 1), 0.25f);
}

TEST(ViewTableBuilder, UntrainedBinsCopyTheNearestDirection) {
  const ViewTableGrid g = SmallGrid();
  ViewTableBuilder builder(g, 2);
  const Eigen::Vector3d front(1.0, 0.0, 0.0), back(-1.0, 0.05, 0.0);
  builder.AddExpectedObservation(CameraAt(front), {{0, 0.9, Eigen::Vector3d::Constant(0.01)}});
  builder.AddExpectedObservation(CameraAt(back), {{1, 0.6, Eigen::Vector3d::Constant(0.01)}});
  const ViewTable t = builder.Build();
  const int near_front = g.BinOf(Eigen::Vector3d(std::cos(0.9), std::sin(0.9), 0.2));
  const int near_back = g.BinOf(Eigen::Vector3d(std::cos(2.5), std::sin(2.5), -0.2));
  EXPECT_FLOAT_EQ(t.DetectProbability(near_front, 0), 0.9f);
  EXPECT_FLOAT_EQ(t.DetectProbability(near_front, 1), 0.0f);
  EXPECT_FLOAT_EQ(t.DetectProbability(near_back, 1), 0.6f);
  EXPECT_FLOAT_EQ(t.DetectProbability(near_back, 0), 0.0f);
}

TEST(ViewTable, SampleDrawsDetectionsAndNoiseWithTheTabulatedStatistics) {
  const ViewTableGrid g = SmallGrid();
  ViewTableBuilder builder(g, 2);
  const Eigen::Isometry3d X_CO = CameraAt(Eigen::Vector3d(1.2, 0.0, 0.0));
  builder.AddExpectedObservation(X_CO, {{0, 0.3, Eigen::Vector3d(0.01, 0.02, 0.03)},
                                        {1, 0.8, Eigen::Vector3d(0.0, 0.0, 0.0)}});
  const ViewTable t = builder.Build();
  const std::vector<Eigen::Vector3d> points{{0.1, 0.0, 0.2}, {0.0, 0.1, 0.0}};
  std::mt19937_64 rng(3);
  const int n = 20000;
  int seen0 = 0, seen1 = 0;
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    for (const SimulatedFeature& s : t.Sample(X_CO, points, rng)) {
      const Eigen::Vector3d r = s.p_C - X_CO * points[s.feature];
      if (s.feature == 0) {
        ++seen0;
        sum_sq += r.cwiseAbs2();
      } else {
        ++seen1;
        EXPECT_LT(r.norm(), 1e-12);
      }
    }
  }
  // Binomial standard errors: 0.0032 and 0.0028.
  EXPECT_NEAR(seen0 / double(n), 0.3, 0.015);
  EXPECT_NEAR(seen1 / double(n), 0.8, 0.015);
  const Eigen::Vector3d rms = (sum_sq / seen0).cwiseSqrt();
  EXPECT_TRUE(test::CompareMatrices(rms, Eigen::Vector3d(0.01, 0.02, 0.03), 0.0015));
}

TEST(ViewTableBuilder, BadObservationsThrow) {
  ViewTableBuilder builder(SmallGrid(), 2);
  EXPECT_THROW(builder.Build(), std::logic_error);
  const Eigen::Isometry3d X_CO = CameraAt(Eigen::Vector3d(1, 0, 0));
  EXPECT_THROW(builder.AddObservation(X_CO, {{5, Eigen::Vector3d::Zero(), true}}),
               std::invalid_argument);
  EXPECT_THROW(builder.AddExpectedObservation(X_CO, {{0, 1.5, Eigen::Vector3d::Zero()}}),
               std::invalid_argument);
  EXPECT_THROW(ViewTableBuilder(SmallGrid(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
