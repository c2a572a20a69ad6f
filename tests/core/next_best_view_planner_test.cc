#include "nbv/core/next_best_view_planner.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include "paper_box_world.h"
#include "planner_rig.h"
#include "test_view_grid.h"

#include "nbv/core/action_space.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Mode = NextBestViewPlannerOptions::Mode;

constexpr double kRingRadius = 1.0;

using World = test::PaperBoxWorld;
const World& GetWorld() { return test::SharedPaperBoxWorld(); }

Odometry AtRingAngle(double angle) {
  Odometry o;
  o.ring_angle_rad = angle;
  o.X_WB = RingBasePose(angle, kRingRadius);
  return o;
}

using Rig = test::PlannerRig;


std::unique_ptr<Rig> MakePlanner(const ModelDatabase& db, Mode mode, int samples,
                                                 int particles, int positions,
                                                 double cost_per_m = 0.0, std::uint64_t seed = 5,
                                                 bool symmetric_outliers = true,
                                                 bool skip_unwinnable = true) {
  RingActionSpaceOptions ring;
  ring.ring_radius_m = kRingRadius;
  ring.num_positions = positions;
  ring.cost_per_m = cost_per_m;
  NextBestViewPlannerOptions po;
  po.mode = mode;
  po.num_samples = samples;
  po.seed = seed;
  po.fast_skip_unwinnable = skip_unwinnable;
  MultiModelTrackerOptions to;
  to.filter.num_particles = particles;
  to.seed = 3;
  to.measurement.symmetric_outliers = symmetric_outliers;
  // The scenarios are stated for Eq. (11) at its floor: three frames teach the motion
  // estimate nothing, and its prior (0.2 rad per sqrt(s) of yaw) would spread a 21 s drive's
  // prediction over 0.9 rad.
  to.motion_noise.initial_weight_s = 0.0;
  return std::make_unique<Rig>(db, std::make_unique<RingActionSpace>(ring), po, to);
}

// Feeds `frames` measurements of model `true_model` at X_WO from ring angle `angle`.
void Observe(Rig& rig, const SyntheticWorld& world, int true_model,
             const Eigen::Isometry3d& X_WO, double angle, int frames, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Isometry3d X_WC = AtRingAngle(angle).X_WB * DefaultRingCameraMount();
  for (int k = 0; k < frames; ++k) {
    rig.tracker.Update(world.Observe(true_model, X_WO, X_WC, 0.2 * k, rng), X_WC);  // F1
  }
}

TEST(NextBestViewPlanner, FastPathAgreesWithReference) {
  // Stated tolerances. Per candidate 0.35 bits: where the distinguishing face is half
  // visible after a long drive (21 s of random walk: 0.23 rad of yaw spread) both
  // estimates carry about 0.1 bits of noise each from drawing the predicted belief with
  // 60 particles, which more Monte Carlo samples do not remove. Over all candidates the
  // mean absolute difference is within 0.08 bits. The fast choice scores within 0.35 bits
  // of the reference's best under the reference, and is the same choice when the
  // reference's best leads by more than twice the per-candidate tolerance.
  constexpr double kGainTolerance = 0.35;
  constexpr double kMeanTolerance = 0.08;
  const World& w = GetWorld();
  const double yaw = 0.3;
  const Eigen::Isometry3d X_WO = Pose6{0.02, 0.0, 0.0, 0.0, 0.0, yaw}.ToIsometry();
  // The distinguishing face (-y in O) faces ring angle yaw - pi/2.
  const double face = yaw - M_PI / 2;
  struct Case {
    double start;
    int true_model;
    double cost_per_m;
  };
  // Face 100 deg counter-clockwise of the robot: +80 deg is the best view. Face straight
  // behind: +-160 deg are mirror images, a tie.
  const double deg = M_PI / 180;
  // Under both outlier models (symmetric_outliers: the default, and the paper's plain one).
  for (const bool symmetric : {true, false}) {
    for (const Case& c : {Case{face - 100 * deg, 0, 0.8}, Case{face + M_PI, 2, 0.1}}) {
      SCOPED_TRACE(symmetric ? "symmetric outliers" : "plain outliers");
      // Every candidate evaluated (no fast_skip_unwinnable), to compare every gain.
      auto fast = MakePlanner(w.db, Mode::kFast, 200, 60, 9, c.cost_per_m, 5, symmetric, false);
      auto reference = MakePlanner(w.db, Mode::kReference, 100, 60, 9, c.cost_per_m, 5, symmetric);
      Observe(*fast, w.world, c.true_model, X_WO, c.start, 3, 21);
      Observe(*reference, w.world, c.true_model, X_WO, c.start, 3, 21);
      const Decision df = fast->SelectAction(AtRingAngle(c.start));
      const Decision dr = reference->SelectAction(AtRingAngle(c.start));
      ASSERT_EQ(df.candidates.size(), dr.candidates.size());
      double max_gain = 0.0, sum_abs = 0.0;
      for (size_t m = 0; m < df.candidates.size(); ++m) {
        EXPECT_NEAR(df.information_gain_bits[m], dr.information_gain_bits[m], kGainTolerance)
            << df.candidates[m].label;
        sum_abs += std::abs(df.information_gain_bits[m] - dr.information_gain_bits[m]);
        max_gain = std::max(max_gain, dr.information_gain_bits[m]);
      }
      EXPECT_LT(sum_abs / df.candidates.size(), kMeanTolerance);
      EXPECT_GT(max_gain, 1.5) << "the case must contain an informative view";
      ASSERT_TRUE(df.has_action());
      ASSERT_TRUE(dr.has_action());
      // The fast choice is as good as the reference's own under the reference's scores.
      // (With per-candidate differences up to kGainTolerance, a lead below twice that can
      // go either way: measured, a 0.13-bit lead of +80 deg over +40 deg under symmetric
      // outliers, where the fast path scores +40 deg 0.15 bits higher.)
      EXPECT_GE(dr.score[df.chosen], dr.score[dr.chosen] - kGainTolerance)
          << df.action().label << " vs " << dr.action().label;
      std::vector<double> sorted = dr.score;
      std::sort(sorted.rbegin(), sorted.rend());
      if (sorted[0] - sorted[1] > 2 * kGainTolerance) {
        EXPECT_EQ(df.chosen, dr.chosen);
      }
    }
  }
}

TEST(NextBestViewPlanner, DescriptorMatchedIdentitiesGiveTheSameDecision) {
  // The training phase labels features by box face, not by identity, and finds the
  // cross-model correspondences from the descriptors (MatchFeatureIdentities): with those
  // identities in the database the fast path decides exactly as with the world's.
  const World& w = GetWorld();
  ModelDatabase faces;
  faces.set_model_set_fingerprint(w.db.model_set_fingerprint());
  for (int i = 0; i < w.db.num_models(); ++i) {
    const ModelEntry& m = w.db.model(i);
    const int id = faces.AddModel(m.name, m.prior);
    for (int f = 0; f < m.num_features(); ++f) {
      faces.AddFeature(id, m.points_O[f], m.descriptors.row(f), w.world.model(i).features[f].face);
    }
    faces.SetViewTable(id, m.view_table);
  }
  faces.SetFeatureIdentities(MatchFeatureIdentities(faces, ModelMatcher(faces, {})));
  const Eigen::Isometry3d X_WO = Pose6{0.0, 0.01, 0.0, 0.0, 0.0, 0.5}.ToIsometry();
  auto a = MakePlanner(w.db, Mode::kFast, 100, 50, 12);
  auto b = MakePlanner(faces, Mode::kFast, 100, 50, 12);
  Observe(*a, w.world, 1, X_WO, 2.0, 2, 8);
  Observe(*b, w.world, 1, X_WO, 2.0, 2, 8);
  const Decision da = a->SelectAction(AtRingAngle(2.0));
  const Decision db = b->SelectAction(AtRingAngle(2.0));
  EXPECT_EQ(da.information_gain_bits, db.information_gain_bits);
  EXPECT_GT(*std::max_element(da.information_gain_bits.begin(), da.information_gain_bits.end()), 1.5);
}

TEST(NextBestViewPlanner, ExpectedGainIsNonNegativeOnThePaperWorld) {
  // Random object yaw, robot position and true model; every candidate's gain (fast path,
  // N = 100) is >= 0 up to Monte Carlo noise (0.02 bits).
  const World& w = GetWorld();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 6; ++trial) {
    const int true_model = trial % 4;
    const Eigen::Isometry3d X_WO = Pose6{0.0, 0.0, 0.0, 0.0, 0.0, angle(rng)}.ToIsometry();
    const double start = angle(rng);
    auto p = MakePlanner(w.db, Mode::kFast, 100, 50, 36, 0.0, 100 + trial);
    Observe(*p, w.world, true_model, X_WO, start, 1 + trial % 3, 50 + trial);
    const Decision d = p->SelectAction(AtRingAngle(start));
    for (size_t m = 0; m < d.candidates.size(); ++m) {
      EXPECT_GE(d.information_gain_bits[m], -0.02) << "trial " << trial << " " << d.candidates[m].label;
      EXPECT_LE(d.information_gain_bits[m], d.current_entropy_bits + 1e-9);
    }
  }
}

TEST(NextBestViewPlanner, SameSeedSameDecision) {
  const World& w = GetWorld();
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  for (Mode mode : {Mode::kFast, Mode::kReference}) {
    const int n = mode == Mode::kFast ? 100 : 5;
    auto a = MakePlanner(w.db, mode, n, 50, 6);
    auto b = MakePlanner(w.db, mode, n, 50, 6);
    Observe(*a, w.world, 1, X_WO, 1.0, 2, 4);
    Observe(*b, w.world, 1, X_WO, 1.0, 2, 4);
    const Decision da = a->SelectAction(AtRingAngle(1.0));
    const Decision db = b->SelectAction(AtRingAngle(1.0));
    EXPECT_EQ(da.chosen, db.chosen);
    EXPECT_EQ(da.information_gain_bits, db.information_gain_bits);
    EXPECT_EQ(da.planner, "information_gain");
  }
}

TEST(NextBestViewPlanner, FastDecisionIsTheSameOnAnyNumberOfThreads) {
  // The fast path scores candidates concurrently on OpenCV's threads; each has its own
  // stream, so the gains must be equal bit for bit to the serial ones, in a state where the
  // belief is still open (every candidate evaluated).
  const World& w = GetWorld();
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const int saved = cv::getNumThreads();
  std::vector<Decision> decisions;
  for (int threads : {1, 2, 4}) {
    cv::setNumThreads(threads);
    auto p = MakePlanner(w.db, Mode::kFast, 100, 200, 12, 0.0, 5, true, false);
    Observe(*p, w.world, 1, X_WO, 1.0, 3, 4);
    decisions.push_back(p->SelectAction(AtRingAngle(1.0)));
  }
  cv::setNumThreads(saved);
  ASSERT_EQ(decisions[0].information_gain_bits.size(), 12u);
  for (double g : decisions[0].information_gain_bits) EXPECT_TRUE(std::isfinite(g));
  for (size_t k = 1; k < decisions.size(); ++k) {
    EXPECT_EQ(decisions[k].chosen, decisions[0].chosen);
    EXPECT_EQ(decisions[k].information_gain_bits, decisions[0].information_gain_bits);
  }
}

TEST(NextBestViewPlanner, ActionCostIsSubtractedFromTheGain) {
  const World& w = GetWorld();
  auto p = MakePlanner(w.db, Mode::kFast, 100, 50, 12, 0.3);
  Observe(*p, w.world, 0, Eigen::Isometry3d::Identity(), M_PI / 2, 2, 6);
  const Decision d = p->SelectAction(AtRingAngle(M_PI / 2));
  for (size_t m = 0; m < d.candidates.size(); ++m) {
    EXPECT_NEAR(d.score[m], d.information_gain_bits[m] - 0.3 * d.candidates[m].travel_m, 1e-12);
    EXPECT_NEAR(d.information_gain_bits[m],
                d.current_entropy_bits - d.expected_entropy_bits[m], 1e-12);
  }
  EXPECT_EQ(d.chosen, SelectBestScore(d.score));
}

TEST(NextBestViewPlanner, SkipsOnlyCandidatesThatCannotBeChosen) {
  // With lambda = 2 bits/m the candidates farther than H_k / 2 m cost more than any gain
  // (E[H+] >= 0): the fast path skips them (NaN) and chooses what evaluating every
  // candidate chooses, with bit-identical gains for the others (each candidate has its own
  // draws).
  const World& w = GetWorld();
  auto make = [&](bool skip) {
    RingActionSpaceOptions ring;
    ring.ring_radius_m = kRingRadius;
    ring.num_positions = 36;
    ring.cost_per_m = 2.0;
    NextBestViewPlannerOptions po;
    po.seed = 5;
    po.fast_skip_unwinnable = skip;
    MultiModelTrackerOptions to;
    to.filter.num_particles = 50;
    to.seed = 3;
    return std::make_unique<Rig>(w.db, std::make_unique<RingActionSpace>(ring), po, to);
  };
  int skipped = 0, evaluated = 0;
  for (int trial = 0; trial < 3; ++trial) {
    auto with_skip = make(true);
    auto without = make(false);
    const double start = 0.7 + 2.0 * trial;
    Observe(*with_skip, w.world, trial, Eigen::Isometry3d::Identity(), start, 2, 30 + trial);
    Observe(*without, w.world, trial, Eigen::Isometry3d::Identity(), start, 2, 30 + trial);
    const Decision a = with_skip->SelectAction(AtRingAngle(start));
    const Decision b = without->SelectAction(AtRingAngle(start));
    ASSERT_EQ(a.current_entropy_bits, b.current_entropy_bits);
    ASSERT_GT(a.current_entropy_bits, 0.0);
    EXPECT_EQ(a.chosen, b.chosen) << "trial " << trial;
    for (size_t m = 0; m < a.candidates.size(); ++m) {
      if (a.candidates[m].cost >= a.current_entropy_bits) {
        ++skipped;
        EXPECT_TRUE(std::isnan(a.information_gain_bits[m]) && std::isnan(a.score[m]) &&
                    std::isnan(a.expected_entropy_bits[m]));
        EXPECT_LE(b.score[m], 0.0) << a.candidates[m].label;  // could not have been u*
      } else {
        ++evaluated;
        EXPECT_EQ(a.information_gain_bits[m], b.information_gain_bits[m]);
        EXPECT_EQ(a.score[m], b.score[m]);
      }
    }
  }
  EXPECT_GT(skipped, 0);
  EXPECT_GT(evaluated, 0);
}

TEST(SelectBestScore, IsAlgorithmOnesArgmaxWithNullWhenNothingGains) {
  EXPECT_EQ(SelectBestScore({0.1, 0.5, 0.5, 0.2}), 1);
  EXPECT_EQ(SelectBestScore({0.0, -0.1}), -1);  // u* = NULL
  EXPECT_EQ(SelectBestScore({}), -1);
  const double not_evaluated = std::nan("");
  EXPECT_EQ(SelectBestScore({not_evaluated, 0.2, not_evaluated}), 1);
  EXPECT_EQ(SelectBestScore({not_evaluated, not_evaluated}), -1);
}

class EmptyActionSpace : public ActionSpace {
 protected:
  std::vector<CandidateAction> DoCandidates(const Odometry&) const override { return {}; }
  std::string DoName() const override { return "empty"; }
};

TEST(NextBestViewPlanner, BadInputThrowsNamingTheValue) {
  const World& w = GetWorld();
  NextBestViewPlannerOptions po;
  po.num_samples = 0;
  EXPECT_THAT([&] { NextBestViewPlanner(std::make_unique<RingActionSpace>(RingActionSpaceOptions{}), po); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("num_samples = 0")));
  po = NextBestViewPlannerOptions{};
  // No action space, and an action space without actions.
  EXPECT_THROW(NextBestViewPlanner(nullptr, po), std::invalid_argument);
  NextBestViewPlanner empty(std::make_unique<EmptyActionSpace>(), po);
  const MultiModelTracker state(w.db, MultiModelTrackerOptions{});
  EXPECT_THAT([&] { empty.Decide(state, AtRingAngle(0.0)); },
              ThrowsMessage<std::logic_error>(HasSubstr("no candidate actions")));
}

TEST(RingActionSpace, CandidatesAreEvenlySpacedRingPosesLookingAtTheCentre) {
  RingActionSpaceOptions o;
  o.ring_radius_m = 1.5;
  o.num_positions = 8;
  o.speed_mps = 0.2;
  o.cost_per_m = 0.1;
  const RingActionSpace space(o);
  const double theta = 0.4;
  Odometry odo;
  odo.ring_angle_rad = theta;
  const auto c = space.Candidates(odo);
  ASSERT_EQ(c.size(), 8u);
  for (int m = 0; m < 8; ++m) {
    const double offset = WrapAngle(2 * M_PI * m / 8);
    EXPECT_NEAR(c[m].ring.target_angle_rad, theta + offset, 1e-12);
    const Eigen::Vector3d p_WB = c[m].X_WB.translation();
    EXPECT_NEAR(p_WB.head<2>().norm(), 1.5, 1e-12);
    EXPECT_NEAR(std::atan2(p_WB.y(), p_WB.x()), WrapAngle(theta + offset), 1e-12);
    // Optical axis horizontal, towards the ring centre; image y points down.
    const Eigen::Vector3d z_C = c[m].X_WC.linear().col(2);
    EXPECT_NEAR(z_C.dot(-p_WB.normalized()), 1.0, 1e-12);
    EXPECT_NEAR(c[m].X_WC.linear().col(1).z(), -1.0, 1e-12);
    EXPECT_NEAR(c[m].X_WC.translation().z(), 0.15, 1e-12);
    EXPECT_NEAR(c[m].travel_m, std::abs(offset) * 1.5, 1e-12);
    EXPECT_NEAR(c[m].duration_s, c[m].travel_m / 0.2, 1e-12);
    EXPECT_NEAR(c[m].cost, 0.1 * c[m].travel_m, 1e-12);
    EXPECT_NEAR(c[m].ring.turn_rate_radps * 1.5, c[m].ring.linear_speed_mps, 1e-12);
    EXPECT_EQ(offset > 0, c[m].ring.linear_speed_mps > 0.0) << "the shorter way round";
    EXPECT_EQ(offset < 0, c[m].ring.linear_speed_mps < 0.0);
  }
  EXPECT_EQ(c[0].ring.linear_speed_mps, 0.0) << "candidate 0 stays";
  o.num_positions = 0;
  EXPECT_THAT([&] { o.Validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("num_positions = 0")));
  o = RingActionSpaceOptions{};
  o.X_BC.linear() *= 2.0;
  EXPECT_THROW(RingActionSpace{o}, std::invalid_argument);
}

}  // namespace
}  // namespace nbv
