#include "nbv/core/multi_model_tracker.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "nbv/core/action_space.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

ViewTableGrid Grid() {
  ViewTableGrid g;
  g.num_azimuth = 36;
  g.num_elevation = 5;
  g.min_elevation_rad = -0.7;
  g.max_elevation_rad = 0.7;
  g.num_distance = 2;
  g.min_distance_m = 0.5;
  g.max_distance_m = 2.0;
  return g;
}

struct World {
  SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 15);
  ModelDatabase db = world.BuildDatabase(Grid(), 2);
};

const World& GetWorld() {
  static const World w;
  return w;
}

MultiModelTrackerOptions Options() {
  MultiModelTrackerOptions o;
  o.filter.num_particles = 150;
  return o;
}

TEST(MultiModelTracker, EveryModelHasAPoseEstimateAndProbabilityEachFrame) {
  const World& w = GetWorld();
  MultiModelTracker t(w.db, Options());
  const Pose6 truth{0.03, -0.02, 0.0, 0.0, 0.0, -0.4};
  // Between the distinguishing face (normal at ring angle -pi/2 - 0.4) and the shared +x face.
  const Eigen::Isometry3d X_WC = RingBasePose(-M_PI / 2 - 0.4 + 0.75, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(2);
  for (int k = 0; k < 4; ++k) {
    const Measurement m = w.world.Observe(2, truth.ToIsometry(), X_WC, 0.3 * k, rng);
    const double h = t.Update(m, X_WC);
    EXPECT_DOUBLE_EQ(h, t.entropy_bits());
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
      const ModelEstimate e = t.Estimate(i);
      EXPECT_TRUE(e.initialized) << "shared faces initialise every model's filter";
      EXPECT_GT(e.num_matches, 3);
      EXPECT_TRUE(std::isfinite(e.log_likelihood));
      EXPECT_GE(e.covariance.diagonal().minCoeff(), 0.0);
      EXPECT_NEAR(PoseDifference(e.mean_X_WO, truth).head<3>().norm(), 0.0, 0.03) << "model " << i;
      sum += e.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  EXPECT_GT(t.belief().probability(2), 0.99);
  EXPECT_GT(t.Estimate(2).num_matches, t.Estimate(0).num_matches);
  EXPECT_EQ(t.num_updates(), 4);
  EXPECT_DOUBLE_EQ(t.last_stamp_s(), 0.9);
}

TEST(MultiModelTracker, CommonRandomNumbersKeepSharedFaceEvidenceExactlyEqual) {
  const World& w = GetWorld();
  MultiModelTracker t(w.db, Options());
  const Eigen::Isometry3d X_WC = RingBasePose(M_PI / 2, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(3);
  for (int k = 0; k < 5; ++k) {
    t.Update(w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.3 * k, rng), X_WC);
  }
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(t.belief().probability(i), 0.25);
}

TEST(MultiModelTracker, MalformedInputThrows) {
  const World& w = GetWorld();
  MultiModelTracker t(w.db, Options());
  Measurement m;
  EXPECT_THROW(t.Update(m, {{}, {}}, Eigen::Isometry3d::Identity()), std::invalid_argument);
  m.stamp_s = std::nan("");
  EXPECT_THROW(t.Update(m, Eigen::Isometry3d::Identity()), std::invalid_argument);
  MultiModelTrackerOptions o = Options();
  o.probability_floor = 0.3;  // 4 models: must be < 0.25
  EXPECT_THROW(MultiModelTracker(w.db, o), std::invalid_argument);
  EXPECT_THROW(t.filter(4), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
