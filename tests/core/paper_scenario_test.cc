// The paper's 4-box scenario (Sec. IV-B, Fig. 2 and 4) on the synthetic world: the
// planner, filters and model probabilities together.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "nbv/core/action_space.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/synthetic_world.h"
#include "planner_rig.h"
#include "test_view_grid.h"

namespace nbv {
namespace {

constexpr double kRingRadius = 1.0;

struct Scenario {
  SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 20);
  ModelDatabase db;
  Scenario() { db = world.BuildDatabase(test::TestViewGrid(), 2); }
};

MultiModelTrackerOptions TrackerOptions() {
  MultiModelTrackerOptions o;
  o.filter.num_particles = 200;
  o.seed = 11;
  return o;
}

using Rig = test::PlannerRig;


std::unique_ptr<Rig> MakePlanner(const ModelDatabase& db, NextBestViewPlannerOptions::Mode mode,
                                 int num_samples) {
  RingActionSpaceOptions ring;
  ring.ring_radius_m = kRingRadius;
  ring.num_positions = 36;
  NextBestViewPlannerOptions po;
  po.mode = mode;
  po.num_samples = num_samples;
  po.seed = 5;
  return std::make_unique<Rig>(db, std::make_unique<RingActionSpace>(ring), po, TrackerOptions());
}

Odometry AtRingAngle(double angle) {
  Odometry o;
  o.ring_angle_rad = angle;
  o.X_WB = RingBasePose(angle, kRingRadius);
  return o;
}

int VisibleDistinguishingFeatures(const SyntheticWorld& world, int model,
                                  const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WC) {
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  int n = 0;
  const auto& features = world.model(model).features;
  for (int f = 0; f < static_cast<int>(features.size()); ++f) {
    if (features[f].face >= 3 && world.IsVisible(model, f, X_CO)) ++n;
  }
  return n;
}

class PaperScenario : public ::testing::TestWithParam<int> {};

TEST_P(PaperScenario, SharedFacesKeepModelsEqualThenBestViewIdentifiesTrueModel) {
  const int true_model = GetParam();
  static const Scenario scenario;  // built once for all four parameters
  const SyntheticWorld& world = scenario.world;
  auto planner = MakePlanner(scenario.db, NextBestViewPlannerOptions::Mode::kFast, 100);
  const RingActionSpaceOptions ring = RingActionSpaceOptions{};
  const Eigen::Isometry3d X_BC = ring.X_BC;

  // The object at the ring centre, yawed a little; its distinguishing -y face points to
  // ring angle about -80 deg. The robot starts at +100 deg: only shared faces in view.
  const Eigen::Isometry3d X_WO = Pose6{0.02, -0.01, 0.0, 0.0, 0.0, 0.17}.ToIsometry();
  const double start = 100.0 * M_PI / 180.0;
  const Odometry odo = AtRingAngle(start);
  const Eigen::Isometry3d X_WC = odo.X_WB * X_BC;
  ASSERT_EQ(VisibleDistinguishingFeatures(world, true_model, X_WO, X_WC), 0);

  std::mt19937_64 rng(100 + true_model);
  double t = 0.0;
  for (int k = 0; k < 6; ++k, t += 0.5) {
    planner->tracker.Update(world.Observe(true_model, X_WO, X_WC, t, rng), X_WC);  // F1
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(planner->tracker.belief().probability(i), 0.25, 0.05)
        << "model " << i << " drifted although only shared faces were seen";
  }

  const Decision d = planner->SelectAction(odo);
  ASSERT_TRUE(d.has_action()) << "no candidate with a positive information gain";
  const CandidateAction& u = d.action();
  EXPECT_GT(d.information_gain_bits[d.chosen], 1.0);
  EXPECT_GE(VisibleDistinguishingFeatures(world, true_model, X_WO, u.X_WC), 5)
      << "the chosen view " << u.label << " does not show the distinguishing face";
  // The current view (candidate 0) offers next to nothing.
  EXPECT_LT(d.information_gain_bits[0], 0.2);

  for (int k = 0; k < 4; ++k, t += 0.5) {
    planner->tracker.Update(world.Observe(true_model, X_WO, u.X_WC, t + u.duration_s, rng),
                            u.X_WC);
  }
  EXPECT_GT(planner->tracker.belief().probability(true_model), 0.99);
  EXPECT_LT(planner->tracker.entropy_bits(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(EachTrueModel, PaperScenario, ::testing::Values(0, 1, 2, 3));

}  // namespace
}  // namespace nbv
