#include "nbv/core/pose_filter.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_view_grid.h"

#include "compare_matrices.h"
#include "nbv/core/action_space.h"
#include "nbv/core/model_belief.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

using test::CompareMatrices;

ViewTableGrid Grid() { return test::TestViewGrid(); }

struct World {
  SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 20);
  ModelDatabase db = world.BuildDatabase(Grid(), 2);
  ModelMatcher matcher{db, ModelMatcherOptions{}};
};

const World& GetWorld() {
  static const World w;
  return w;
}

// The camera on the ring at 45 deg: two lateral faces in view.
Eigen::Isometry3d Camera(double angle = M_PI / 4) {
  return RingBasePose(angle, 1.0) * DefaultRingCameraMount();
}

TEST(PoseFilter, MarginalLikelihoodIsTheWeightedMeanOfParticleLikelihoods) {  // Eq. (10), (12)
  const World& w = GetWorld();
  PoseFilterOptions o;
  o.resample_ess_fraction = 1e-9;  // keep the weights to inspect them
  o.reinitialize_when_lost = false;
  PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, 1);
  const std::vector<Pose6> particles{{0, 0, 0, 0, 0, 0}, {0.01, 0, 0, 0, 0, 0.02},
                                     {-0.02, 0.01, 0, 0, 0, -0.03}};
  const std::vector<double> prior{0.5, 0.3, 0.2};
  f.SetParticles(particles, prior);
  std::mt19937_64 rng(2);
  const Measurement m = w.world.Observe(0, Eigen::Isometry3d::Identity(), Camera(), 0, rng);
  const auto matches = w.matcher.MatchModel(m, 0);
  const MeasurementModel mm(w.db.model(0), MeasurementModelOptions{});
  const PreparedMeasurement p = mm.Prepare(m, matches);
  std::vector<double> log_terms;
  for (int i = 0; i < 3; ++i) {
    log_terms.push_back(std::log(prior[i]) +
                        mm.LogLikelihood(p, Camera().inverse() * particles[i].ToIsometry()));
  }
  const double expected = LogSumExp(log_terms);
  EXPECT_NEAR(f.Update(m, matches, Camera()), expected, 1e-9 * std::abs(expected));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.weights()[i], std::exp(log_terms[i] - expected), 1e-9);
  }
}

TEST(PoseFilter, MeanAndCovarianceWrapAngles) {
  const World& w = GetWorld();
  PoseFilter f(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 1);
  // Two particles either side of +-pi in yaw, equal weights: mean yaw pi, spread 0.1.
  f.SetParticles({{1, 0, 0, 0, 0, M_PI - 0.1}, {3, 0, 0, 0, 0, -M_PI + 0.1}}, {1.0, 1.0});
  const Pose6 mean = f.Mean();
  EXPECT_NEAR(mean.x, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(mean.gamma), M_PI, 1e-9);
  const Matrix6d cov = f.Covariance();
  EXPECT_NEAR(cov(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(cov(5, 5), 0.01, 1e-9);
  EXPECT_NEAR(cov(0, 5), 0.1, 1e-9);  // (-1)(-0.1) and (+1)(+0.1), halved
  // Both at once are exactly the two apart (the mean computed once).
  const PoseFilter::Moments moments = f.MeanAndCovariance();
  EXPECT_EQ(moments.mean.ToVector(), mean.ToVector());
  EXPECT_EQ(moments.covariance, cov);
}

TEST(PoseFilter, StoredMomentsAreDroppedWhenTheParticlesChange) {
  // StoreMoments keeps MeanAndCovariance() bit-identical to computing it; each change of
  // the particle set (Predict, Update, SetParticles, Initialize) must drop it, or Mean()
  // would report the set before the change.
  const World& w = GetWorld();
  PoseFilterOptions o;
  o.num_particles = 200;
  PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, 11);
  auto expect_fresh = [&](const char* after) {
    const Pose6 mean = PoseMean(f.particles(), f.weights());
    EXPECT_EQ(f.Mean().ToVector(), mean.ToVector()) << after;
    EXPECT_EQ(f.Covariance(), PoseResidualCovariance(f.particles(), f.weights(), mean)) << after;
  };
  f.StoreMoments();  // uninitialised: nothing to store
  f.Initialize(Pose6{0.01, 0.0, 0.0, 0.0, 0.0, 0.2}, Vector6d::Constant(0.02));
  f.StoreMoments();
  expect_fresh("StoreMoments");
  f.Predict(1.0);
  expect_fresh("Predict");
  f.StoreMoments();
  std::mt19937_64 rng(4);
  const Measurement m = w.world.Observe(0, Eigen::Isometry3d::Identity(), Camera(), 0, rng);
  f.Update(m, w.matcher.MatchModel(m, 0), Camera());
  expect_fresh("Update");
  f.StoreMoments();
  f.SetParticles({{0.1, 0, 0, 0, 0, 0}, {0.3, 0, 0, 0, 0, 0}}, {1.0, 3.0});
  expect_fresh("SetParticles");
  EXPECT_NEAR(f.Mean().x, 0.25, 1e-12);
  f.StoreMoments();
  f.Initialize(Pose6{-0.2, 0.0, 0.0, 0.0, 0.0, 0.0}, Vector6d::Zero());
  expect_fresh("Initialize");
  EXPECT_NEAR(f.Mean().x, -0.2, 1e-12);
}

TEST(PoseFilter, PredictIsARandomWalkWithTheConfiguredSpread) {  // Eq. (11)
  const World& w = GetWorld();
  PoseFilterOptions o;
  o.num_particles = 20000;
  PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, 3);
  f.Initialize(Pose6{}, Vector6d::Zero());
  f.Predict(4.0);
  const Vector6d expected_var =
      o.motion_sigma_per_sqrt_s.cwiseAbs2() * 4.0 + o.min_step_sigma.cwiseAbs2();
  const Vector6d var = f.Covariance().diagonal();
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(var[k] / expected_var[k], 1.0, 0.05) << "axis " << k;
  EXPECT_THROW(f.Predict(-1.0), std::invalid_argument);
}

TEST(PoseFilter, InitialisesItselfFromTheFirstMeasurement) {
  const World& w = GetWorld();
  PoseFilter f(w.db.model(1), PoseFilterOptions{}, MeasurementModelOptions{}, 4);
  const Pose6 truth{0.03, -0.02, 0.0, 0.0, 0.0, 0.4};
  std::mt19937_64 rng(5);
  const Measurement m = w.world.Observe(1, truth.ToIsometry(), Camera(), 0, rng);
  ASSERT_FALSE(f.initialized());
  f.Update(m, w.matcher.MatchModel(m, 1), Camera());
  ASSERT_TRUE(f.initialized());
  const Vector6d err = PoseMinus(f.Mean(), truth);
  EXPECT_LT(err.head<3>().norm(), 0.02);
  EXPECT_LT(err.tail<3>().cwiseAbs().maxCoeff(), 0.05);
  // With nothing matched it stays uninitialised and reports the clutter-only likelihood.
  PoseFilter g(w.db.model(1), PoseFilterOptions{}, MeasurementModelOptions{}, 4);
  Measurement nothing = m;
  const double ll = g.Update(nothing, {}, Camera());
  EXPECT_FALSE(g.initialized());
  const MeasurementModelOptions mo;  // symmetric outliers: an unmatched point is eps * c
  EXPECT_NEAR(ll, m.features.size() * std::log(mo.outlier_probability * mo.clutter_density_per_m3),
              1e-9);
}

// Tracks an object doing a planar random walk, seen from a camera driving slowly around
// the ring; returns (position RMSE, max-axis orientation RMSE) over frames >= skip.
struct TrackResult {
  double position_rmse = 0.0;
  double orientation_rmse = 0.0;
  double final_position_error = 0.0;
  double final_orientation_error = 0.0;
  int reinitializations = 0;
};

TrackResult Track(int frames, int kidnap_frame, bool reinitialize, std::uint64_t seed) {
  const World& w = GetWorld();
  PoseFilterOptions o;
  o.num_particles = 300;
  o.reinitialize_when_lost = reinitialize;
  // The random walk the truth follows below (a PoseFilter on its own does not adapt it;
  // MultiModelTracker does).
  o.motion_sigma_per_sqrt_s << 0.02, 0.02, 0.005, 0.01, 0.01, 0.05;
  PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double dt = 0.2;
  Pose6 truth{0.0, 0.0, 0.0, 0.0, 0.0, 0.3};
  f.Initialize(truth);
  double se_pos = 0.0, se_rot = 0.0;
  int count = 0;
  TrackResult r;
  for (int k = 0; k < frames; ++k) {
    // True motion: planar random walk, 2 cm and 0.05 rad per sqrt(s).
    truth.x += 0.02 * std::sqrt(dt) * n(rng);
    truth.y += 0.02 * std::sqrt(dt) * n(rng);
    truth.gamma = WrapAngle(truth.gamma + 0.05 * std::sqrt(dt) * n(rng));
    if (k == kidnap_frame) {
      truth.x += 0.12;
      truth.y -= 0.10;
      truth.gamma = WrapAngle(truth.gamma + 0.9);
    }
    const Eigen::Isometry3d X_WC = Camera(M_PI / 4 + 0.01 * k);
    const Measurement m = w.world.Observe(0, truth.ToIsometry(), X_WC, k * dt, rng);
    f.Predict(dt);
    f.Update(m, w.matcher.MatchModel(m, 0), X_WC);
    const Vector6d err = PoseMinus(f.Mean(), truth);
    if (k >= 5 && (kidnap_frame < 0 || k < kidnap_frame)) {
      se_pos += err.head<3>().squaredNorm();
      se_rot += err.tail<3>().squaredNorm() / 3.0;
      ++count;
    }
    r.final_position_error = err.head<3>().norm();
    r.final_orientation_error = err.tail<3>().cwiseAbs().maxCoeff();
  }
  r.position_rmse = std::sqrt(se_pos / std::max(count, 1));
  r.orientation_rmse = std::sqrt(se_rot / std::max(count, 1));
  r.reinitializations = f.num_reinitializations();
  return r;
}

TEST(PoseFilter, TracksARandomWalkWithinStatedErrorBounds) {
  const TrackResult r = Track(60, -1, true, 7);
  RecordProperty("position_rmse_m", std::to_string(r.position_rmse));
  RecordProperty("orientation_rmse_rad", std::to_string(r.orientation_rmse));
  // Over seeds 1-12 the RMSEs were 3.7-7.1 mm and 0.011-0.022 rad.
  EXPECT_LT(r.position_rmse, 0.01) << "position RMSE (m)";
  EXPECT_LT(r.orientation_rmse, 0.03) << "orientation RMSE (rad, per axis)";
  EXPECT_EQ(r.reinitializations, 0) << "a tracked object must not be reported lost";
}

TEST(PoseFilter, RecoversAfterAKidnap) {
  const TrackResult r = Track(40, 30, true, 8);
  EXPECT_GE(r.reinitializations, 1);
  // Ten frames after the kidnap (over seeds 1-12: <= 1.3 cm, <= 0.06 rad).
  EXPECT_LT(r.final_position_error, 0.02);
  EXPECT_LT(r.final_orientation_error, 0.08);
  // Without re-initialisation the same kidnap is not recovered: the check above matters.
  const TrackResult stuck = Track(40, 30, false, 8);
  EXPECT_GT(stuck.final_position_error, 0.05);
}

// Matched points of model 0 seen at X_CO (2 mm noise), then `num_wrong` wrong matches:
// model features paired with measured points anywhere in front of the camera.
struct SyntheticMatches {
  Measurement measurement;
  std::vector<FeatureMatch> matches;
};
SyntheticMatches MatchesWithOutliers(const ModelEntry& model, const Eigen::Isometry3d& X_CO,
                                     int num_true, int num_wrong, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> anywhere(-0.5, 0.5);
  std::uniform_int_distribution<int> feature(0, model.num_features() - 1);
  SyntheticMatches out;
  auto add = [&](int f, const Eigen::Vector3d& p_C) {
    StereoFeature sf;
    sf.p_C = p_C;
    sf.cov_C = 0.002 * 0.002 * Eigen::Matrix3d::Identity();
    out.matches.push_back({static_cast<int>(out.measurement.features.size()), f, 0.0f});
    out.measurement.features.push_back(sf);
  };
  for (int k = 0; k < num_true; ++k) {
    const int f = feature(rng);
    add(f, X_CO * model.points_O[f] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  for (int k = 0; k < num_wrong; ++k) {
    add(feature(rng), Eigen::Vector3d(anywhere(rng), anywhere(rng), 1.0 + anywhere(rng)));
  }
  return out;
}

// The filter's RANSAC (rigid_alignment.cc) through InitializeFromMeasurement, which keeps
// its hypothesis as particle 0.
// The lost check allows the frame's common translation error (as the shared support's
// does): a set off by 2.5 cm is lost against the points' own covariances, so the filter
// re-initialises from RANSAC, but not when the caller allows a common error of 1 cm sd;
// both counts are of the most probable particle (MostProbableParticleInliers).
TEST(PoseFilter, LostCheckAllowsTheFramesCommonError) {
  const World& w = GetWorld();
  const Pose6 truth{0.0, 0.0, 0.0, 0.0, 0.0, 0.3};
  std::mt19937_64 rng(11);
  const Measurement m = w.world.Observe(0, truth.ToIsometry(), Camera(), 0, rng);
  const std::vector<FeatureMatch> matches = w.matcher.MatchModel(m, 0);
  Pose6 off = truth;
  off.x += 0.025;
  const double common = 0.01 * 0.01;
  PoseFilterOptions o;
  o.num_particles = 50;
  for (const double v : {0.0, common}) {
    PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, 3);
    std::vector<double> weights(50, 1.0);
    weights[7] = 2.0;  // the most probable particle: the one the check counts with
    std::vector<Pose6> particles(50, truth);  // all but the most probable are right
    particles[7] = off;
    f.SetParticles(particles, weights);
    const PreparedMeasurement prepared = f.measurement_model().Prepare(m, matches);
    const int n = static_cast<int>(prepared.matched.size());
    ASSERT_GE(n, 20);
    const int top = f.MostProbableParticleInliers(prepared, Camera(), v);
    if (v == 0.0) {
      EXPECT_LT(top, o.lost_inlier_fraction * n) << "2.5 cm is lost against the own covariances";
    } else {
      EXPECT_GE(top, o.lost_inlier_fraction * n) << "but not with 1 cm of common error";
    }
    // All particles at the offset: the update keeps it most probable.
    f.SetParticles(std::vector<Pose6>(50, off), std::vector<double>(50, 1.0));
    f.Update(m, matches, Camera(), 1.0, 1.0, v);
    EXPECT_EQ(f.num_reinitializations(), v == 0.0 ? 1 : 0) << "common variance " << v;
  }
}

TEST(PoseFilter, InitialisationFindsThePoseAmongOutliers) {
  const World& w = GetWorld();
  const Pose6 truth{0.03, -0.02, 0.01, 0.1, -0.05, 2.5};
  std::mt19937_64 rng(2);
  const SyntheticMatches s = MatchesWithOutliers(
      w.db.model(0), Camera().inverse() * truth.ToIsometry(), 60, 40, rng);  // 40 % wrong
  PoseFilter f(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 7);
  ASSERT_TRUE(f.InitializeFromMeasurement(s.measurement, s.matches, Camera()));
  // 2 mm noise on 60 points: the fit is good to a few millimetres and below a degree.
  const Vector6d err = PoseMinus(f.particles()[0], truth);
  EXPECT_LT(err.head<3>().norm(), 0.004) << err.transpose();
  EXPECT_LT(err.tail<3>().norm(), 0.015) << err.transpose();
  // The same seed gives the same hypothesis.
  PoseFilter g(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 7);
  ASSERT_TRUE(g.InitializeFromMeasurement(s.measurement, s.matches, Camera()));
  EXPECT_EQ(f.particles()[0].ToVector(), g.particles()[0].ToVector());
}

TEST(PoseFilter, InitialisationNeedsEnoughConsistentMatches) {
  const World& w = GetWorld();
  std::mt19937_64 rng(5);
  PoseFilter f(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 3);
  // Fewer matches than min_hypothesis_inliers (5).
  const SyntheticMatches few = MatchesWithOutliers(w.db.model(0), Camera().inverse(), 4, 0, rng);
  EXPECT_FALSE(f.InitializeFromMeasurement(few.measurement, few.matches, Camera()));
  EXPECT_FALSE(f.initialized());
  // Only wrong matches: no hypothesis explains min_hypothesis_inliers of them.
  const SyntheticMatches wrong = MatchesWithOutliers(w.db.model(0), Camera().inverse(), 0, 40, rng);
  EXPECT_FALSE(f.InitializeFromMeasurement(wrong.measurement, wrong.matches, Camera()));
  EXPECT_FALSE(f.initialized());
}

TEST(PoseFilter, SameSeedSameParticles) {
  const World& w = GetWorld();
  std::mt19937_64 rng(9);
  const Measurement m = w.world.Observe(0, Eigen::Isometry3d::Identity(), Camera(), 0, rng);
  const auto matches = w.matcher.MatchModel(m, 0);
  PoseFilter a(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 42);
  PoseFilter b(w.db.model(0), PoseFilterOptions{}, MeasurementModelOptions{}, 42);
  for (int k = 0; k < 3; ++k) {
    a.Predict(0.1);
    b.Predict(0.1);
    EXPECT_EQ(a.Update(m, matches, Camera()), b.Update(m, matches, Camera()));
  }
  EXPECT_EQ(a.Mean().ToVector(), b.Mean().ToVector());
}

// Progressive correction (PoseFilterOptions::progressive_correction) against an independent
// sample of the same posterior: the predicted set is a spread of 2 cm and 0.1 rad about the
// truth, the likelihood (~100 points, tempered by `kExponent`) is far narrower, so one
// step keeps a handful of 500 particles. The reference is one step of importance sampling
// with 200000 particles of the same prior, whose sample of the posterior is large. The
// corrected filter's standard deviations must match the reference's; the one-step filter's
// fall far short (its covariance, estimated from a few particles, is overconfident).
struct NarrowPosterior {
  Vector6d sd;   // per-axis standard deviation of the posterior sample
  double ess;    // its effective sample size
  int steps;     // the steps the update took
};

NarrowPosterior UpdateOnce(int particles, bool progressive, std::uint64_t seed) {
  constexpr double kExponent = 0.06;
  const World& w = GetWorld();
  std::mt19937_64 rng(11);
  const Measurement m = w.world.Observe(0, Eigen::Isometry3d::Identity(), Camera(), 0, rng);
  const auto matches = w.matcher.MatchModel(m, 0);
  PoseFilterOptions o;
  o.num_particles = particles;
  o.reinitialize_when_lost = false;
  o.resample_ess_fraction = 1e-9;  // keep the posterior's weights to read its sample size
  o.progressive_correction = progressive;
  o.correction_ess_fraction = 0.25;
  PoseFilter f(w.db.model(0), o, MeasurementModelOptions{}, seed);
  f.Initialize(Pose6{}, (Vector6d() << 0.01, 0.01, 0.01, 0.05, 0.05, 0.05).finished());
  f.Update(m, matches, Camera(), kExponent, kExponent);
  return {f.Covariance().diagonal().cwiseSqrt(), f.last_update_ess(), f.last_correction_steps()};
}

// Whether every axis' standard deviation is within [0.7, 1.4] of the reference's.
bool SpreadMatches(const NarrowPosterior& p, const NarrowPosterior& reference) {
  const Eigen::Array<double, 6, 1> ratio = p.sd.array() / reference.sd.array();
  return ratio.minCoeff() > 0.7 && ratio.maxCoeff() < 1.4;
}

TEST(PoseFilter, ProgressiveCorrectionSamplesANarrowPosteriorLikeAFarLargerSet) {
  const NarrowPosterior reference = UpdateOnce(200000, false, 3);
  ASSERT_GT(reference.ess, 1000.0) << "the reference must sample the posterior well";
  int one_step_matches = 0;
  for (std::uint64_t seed : {3, 4, 5, 6}) {
    const NarrowPosterior corrected = UpdateOnce(500, true, seed);
    EXPECT_GT(corrected.steps, 1);
    EXPECT_GE(corrected.ess, 0.25 * 500 * 0.99);
    EXPECT_TRUE(SpreadMatches(corrected, reference))
        << "seed " << seed << ": sd " << corrected.sd.transpose() << ", reference "
        << reference.sd.transpose();
    const NarrowPosterior one_step = UpdateOnce(500, false, seed);
    EXPECT_EQ(one_step.steps, 1);
    EXPECT_LT(one_step.ess, 20.0) << "the case needs a likelihood one step cannot take";
    one_step_matches += SpreadMatches(one_step, reference);
  }
  EXPECT_EQ(one_step_matches, 0) << "without it the spread is misestimated";
}

TEST(PoseFilterOptions, InvalidValuesThrowNamingTheField) {
  PoseFilterOptions o;
  o.num_particles = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = PoseFilterOptions{};
  o.motion_sigma_per_sqrt_s[2] = -1.0;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motion_sigma_per_sqrt_s[2]"), std::string::npos);
  }
  o = PoseFilterOptions{};
  o.resample_ess_fraction = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = PoseFilterOptions{};
  o.correction_ess_fraction = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = PoseFilterOptions{};
  o.max_correction_steps = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
