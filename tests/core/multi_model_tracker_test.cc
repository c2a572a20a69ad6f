#include "nbv/core/multi_model_tracker.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "paper_box_world.h"
#include "test_view_grid.h"

#include "nbv/core/action_space.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

ViewTableGrid Grid() { return test::TestViewGrid(); }

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using World = test::PaperBoxWorld;
const World& GetWorld() { return test::SharedPaperBoxWorld(); }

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
      EXPECT_NEAR(PoseMinus(e.mean_X_WO, truth).head<3>().norm(), 0.0, 0.03) << "model " << i;
      sum += e.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  EXPECT_GT(t.belief().probability(2), 0.99);
  EXPECT_GT(t.Estimate(2).num_matches, t.Estimate(0).num_matches);
  EXPECT_EQ(t.num_updates(), 4);
  EXPECT_DOUBLE_EQ(t.last_stamp_s(), 0.9);
}

// A kidnapped object is lost and found again, with or without shared support, and the
// tracker counts it: the shared support's re-initialisations, or the sum of the models'
// own filters' (each filter runs PoseFilter's check on its own matches).
TEST(MultiModelTracker, CountsTheReinitialisationsAfterAKidnap) {
  const World& w = GetWorld();
  for (const bool shared : {true, false}) {
    MultiModelTrackerOptions o = Options();
    o.shared_support = shared;
    o.pose_negative_information = !shared;  // what independent filters need
    MultiModelTracker t(w.db, o);
    Pose6 truth{0.03, -0.02, 0.0, 0.0, 0.0, -0.4};
    std::mt19937_64 rng(4);
    for (int k = 0; k < 16; ++k) {
      if (k == 10) {
        EXPECT_EQ(t.num_reinitializations(), 0) << "shared " << shared << ": tracked";
        truth = Pose6{0.25, 0.2, 0.0, 0.0, 0.0, 0.5};  // moved 0.3 m and turned 0.9 rad
      }
      const Eigen::Isometry3d X_WC = RingBasePose(0.35 + 0.05 * k, 1.0) * DefaultRingCameraMount();
      t.Update(w.world.Observe(2, truth.ToIsometry(), X_WC, 0.2 * k, rng), X_WC);
    }
    EXPECT_GE(t.num_reinitializations(), 1) << "shared " << shared;
    int per_filter = 0;
    for (int i = 0; i < t.num_models(); ++i) per_filter += t.filter(i).num_reinitializations();
    EXPECT_EQ(t.num_reinitializations(), shared ? t.num_shared_reinitializations() : per_filter)
        << "shared " << shared;
    EXPECT_LT(PoseMinus(t.Estimate(2).mean_X_WO, truth).head<3>().norm(), 0.03)
        << "shared " << shared << ": found again";
  }
}

// Eq. (12)'s exponent kappa comes from pose_frame_position_sigma_m and the kappa in Eq.
// (10)'s tau from frame_position_sigma_m: a tracker whose pose sigma is half its evidence
// sigma gets a larger pose exponent, at most 4 times (sigma^-2) the evidence's (less as the
// points' own noise counts too: 2.1 here), and the same evidence (so the same belief) as one whose two sigmas
// are equal; then kappa_pose nu is the evidence exponent.
TEST(MultiModelTracker, ThePoseAndTheEvidenceTakeTheirOwnCommonModeExponent) {
  const World& w = GetWorld();
  MultiModelTrackerOptions split = Options();
  split.evidence.frame_position_sigma_m = 0.002;
  split.evidence.pose_frame_position_sigma_m = 0.001;
  MultiModelTrackerOptions same = split;
  same.evidence.pose_frame_position_sigma_m = 0.002;
  MultiModelTracker a(w.db, split), b(w.db, same);
  const Eigen::Isometry3d X_WC = RingBasePose(0.3, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(4);
  const Measurement m = w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.0, rng);
  a.Update(m, X_WC);
  b.Update(m, X_WC);
  EXPECT_DOUBLE_EQ(a.last_evidence_exponent(), b.last_evidence_exponent());
  EXPECT_NEAR(b.last_common_mode_exponent() * b.last_view_novelty(), b.last_evidence_exponent(),
              1e-15);
  const double ratio = a.last_common_mode_exponent() / b.last_common_mode_exponent();
  EXPECT_GT(ratio, 1.5);
  EXPECT_LE(ratio, 4.0 + 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(a.belief().probability(i), b.belief().probability(i)) << "model " << i;
  }
}

// pose_common_mode_marginal changes what the particles are weighted with and nothing else:
// the first frame's evidence (of the same initial support) is exactly that of the power
// likelihood, the pose estimates then differ; it needs the shared support. (The marginal
// itself is tested against the joint Gaussian in measurement_model_test.)
TEST(MultiModelTracker, TheCommonModeMarginalChangesOnlyThePoseUpdate) {
  const World& w = GetWorld();
  MultiModelTrackerOptions power = Options();
  MultiModelTrackerOptions marginal = power;
  marginal.pose_common_mode_marginal = true;
  MultiModelTracker a(w.db, power), b(w.db, marginal);
  const Eigen::Isometry3d X_WC = RingBasePose(0.3, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(4);
  for (int k = 0; k < 4; ++k) {
    const Measurement m = w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.2 * k, rng);
    a.Update(m, X_WC);
    b.Update(m, X_WC);
    if (k == 0) {
      for (int i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(a.belief().probability(i), b.belief().probability(i)) << "model " << i;
      }
      EXPECT_DOUBLE_EQ(a.last_evidence_exponent(), b.last_evidence_exponent());
    }
  }
  EXPECT_GT((a.Estimate(1).covariance - b.Estimate(1).covariance).norm(),
            1e-3 * a.Estimate(1).covariance.norm());
  MultiModelTrackerOptions unshared = marginal;
  unshared.shared_support = false;
  unshared.pose_negative_information = true;
  EXPECT_THROW(MultiModelTracker(w.db, unshared), std::invalid_argument);
}

// With the marginal, a model whose matched terms are an earlier model's takes that model's
// marginal instead of computing it again (share_identical_terms): the particle weights are
// bit for bit those of every model computing its own, on a view of shared faces only (all
// four copy) and on views with a face that names a model (whose terms differ).
TEST(MultiModelTracker, CopiedCommonModeMarginalsAreTheModelsOwn) {
  const World& w = GetWorld();
  MultiModelTrackerOptions copied = Options();
  copied.pose_common_mode_marginal = true;
  MultiModelTrackerOptions own = copied;
  own.share_identical_terms = false;
  // Model 1's distinguishing face, at the identity pose, faces ring angle -pi/2.
  for (const double angle : {M_PI / 2, -M_PI / 2, -M_PI / 2 + 0.5}) {
    MultiModelTracker a(w.db, copied), b(w.db, own);
    const Eigen::Isometry3d X_WC = RingBasePose(angle, 1.0) * DefaultRingCameraMount();
    std::mt19937_64 rng(4);
    const Measurement m = w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.0, rng);
    a.Update(m, X_WC);
    b.Update(m, X_WC);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(a.filter(i).weights(), b.filter(i).weights()) << "model " << i << ", ring angle " << angle;
    }
  }
}

// last_detection_log_likelihoods: the evidence exponent times the mean, under the model's
// predicted weights, of the likelihood with the detection terms less the likelihood
// without, model by model, against each filter's own likelihoods of the same support (the
// first frame: uniform weights on the initial support, which no resampling replaces here,
// nor the Laplace proposal, which would redraw the support after the evidence is taken).
// With the marginal too, and on views with and without the face that names model 1.
TEST(MultiModelTracker, TheDetectionTermsShareOfTheEvidenceIsReported) {
  const World& w = GetWorld();
  for (const bool marginal : {false, true}) {
    for (const double angle : {-M_PI / 2, 0.3}) {
      MultiModelTrackerOptions o = Options();
      o.pose_common_mode_marginal = marginal;
      o.filter.resample_ess_fraction = 1e-9;
      o.filter.reinitialize_when_lost = false;
      o.laplace_initial_proposal = false;
      MultiModelTracker t(w.db, o);
      const Eigen::Isometry3d X_WC = RingBasePose(angle, 1.0) * DefaultRingCameraMount();
      std::mt19937_64 rng(5);
      const Measurement m = w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.0, rng);
      const std::vector<std::vector<FeatureMatch>> matches = t.matcher().Match(m);
      t.Update(m, matches, X_WC);
      ASSERT_EQ(t.last_detection_log_likelihoods().size(), 4u);
      for (int i = 0; i < 4; ++i) {
        const PoseFilter& f = t.filter(i);
        const PreparedMeasurement prepared = f.measurement_model().Prepare(m, matches[i]);
        std::vector<double> without;
        const std::vector<double> with = f.ParticleLogLikelihoods(prepared, X_WC, &without);
        double mean = 0.0;
        for (size_t p = 0; p < with.size(); ++p) mean += (with[p] - without[p]) / with.size();
        const double expected = t.last_evidence_exponent() * mean;
        EXPECT_NEAR(t.last_detection_log_likelihoods()[i], expected, 1e-9 * (1.0 + std::abs(expected)))
            << "model " << i << ", marginal " << marginal << ", ring angle " << angle;
      }
    }
  }
  MultiModelTrackerOptions single = Options();
  single.pose_negative_information = true;
  MultiModelTracker t(w.db, single);
  const Eigen::Isometry3d X_WC = RingBasePose(0.3, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(5);
  t.Update(w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.0, rng), X_WC);
  EXPECT_TRUE(std::isnan(t.last_detection_log_likelihoods()[0])) << "not computed with one likelihood";
}

TEST(MultiModelTracker, CommonRandomNumbersKeepSharedFaceEvidenceExactlyEqual) {
  const World& w = GetWorld();
  MultiModelTracker t(w.db, Options());
  const Eigen::Isometry3d X_WC = RingBasePose(M_PI / 2, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(3);
  for (int k = 0; k < 5; ++k) {
    t.Update(w.world.Observe(1, Eigen::Isometry3d::Identity(), X_WC, 0.3 * k, rng), X_WC);
  }
  // Bit-identical to each other; 0.25 up to the rounding of five normalisations.
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(t.belief().probability(i), t.belief().probability(0));
    EXPECT_NEAR(t.belief().probability(i), 0.25, 1e-12);
  }
}

// A database trained the way the training phase does it: from noisy simulated views of
// each model separately (own random stream per model), so the shared faces' detection
// statistics differ between models by sampling noise.
ModelDatabase SampledDatabase(const SyntheticWorld& world, const ViewTableGrid& grid) {
  ModelDatabase db;
  for (int i = 0; i < world.num_models(); ++i) {
    const SyntheticModel& m = world.model(i);
    const int id = db.AddModel(m.name, m.prior);
    for (const SyntheticFeature& f : m.features) {
      db.AddFeature(id, f.p_O, world.Descriptor(f.identity), f.face);
    }
    ViewTableBuilder builder(grid, static_cast<int>(m.features.size()));
    std::mt19937_64 rng(1000 + i);
    for (int b = 0; b < grid.num_bins(); ++b) {
      const Eigen::Isometry3d X_OC = LookAt(grid.BinCenter(b), Eigen::Vector3d(0, 0, 0.15));
      for (int view = 0; view < 3; ++view) {
        SyntheticObservationTruth truth;
        const Measurement obs = world.Observe(i, Eigen::Isometry3d::Identity(), X_OC, 0, rng, &truth);
        std::vector<ViewTableBuilder::Detection> det;
        for (size_t k = 0; k < obs.features.size(); ++k) {
          const int f = truth.model_feature[k];
          if (f < 0) continue;
          det.push_back({f, obs.features[k].p_C - X_OC.inverse() * m.features[f].p_O, true});
        }
        builder.AddObservation(X_OC.inverse(), det);
      }
    }
    db.SetViewTable(id, builder.Build());
  }
  return db;
}

TEST(MultiModelTracker, PooledViewStatisticsKeepSeparatelyTrainedSharedFacesEqual) {
  const SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 15);
  ModelDatabase db = SampledDatabase(world, Grid());
  const ModelMatcher matcher(db, ModelMatcherOptions{});
  const auto identity = MatchFeatureIdentities(db, matcher);
  // The descriptors recover the world's identities exactly (face labels would not).
  for (int i = 0; i < 4; ++i) {
    for (int f = 0; f < 60; ++f) {
      for (int j = 0; j < 4; ++j) {
        for (int g = 0; g < 60; ++g) {
          EXPECT_EQ(identity[i][f] == identity[j][g],
                    world.model(i).features[f].identity == world.model(j).features[g].identity);
        }
      }
    }
  }
  const Eigen::Isometry3d X_WC = RingBasePose(M_PI / 2 + 0.5, 1.0) * DefaultRingCameraMount();
  auto run = [&](const ModelDatabase& database) {
    MultiModelTracker t(database, Options());
    std::mt19937_64 rng(4);
    for (int k = 0; k < 10; ++k) {
      t.Update(world.Observe(0, Eigen::Isometry3d::Identity(), X_WC, 0.3 * k, rng), X_WC);
    }
    double worst = 0.0;
    for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(t.belief().probability(i) - 0.25));
    return worst;
  };
  db.SetFeatureIdentities(identity);
  const double drift_raw = run(db);
  db.PoolSharedViewStatistics();
  const double drift_pooled = run(db);
  EXPECT_GT(drift_raw, 0.05) << "separately trained tables drift (else this test shows nothing)";
  EXPECT_LT(drift_pooled, 0.05);
  // Pooled tables agree exactly across models for the shared features.
  for (int b = 0; b < Grid().num_bins(); b += 7) {
    for (int f = 0; f < 45; ++f) {
      EXPECT_EQ(db.model(0).view_table.DetectProbability(b, f),
                db.model(3).view_table.DetectProbability(b, f));
    }
  }
}

// Progressive correction on the shared support (PoseFilterOptions::progressive_correction):
// an object that moves by the very random walk the filter predicts with, 2 cm and 0.1 rad
// per sqrt(s) (an operator turning it), seen from one view. The prediction is then far wider
// than a frame's likelihood: in one step a handful of particles carry each update and the
// covariance they report is far smaller than the error; in steps the sample keeps the
// requested fraction and the NEES falls from ~1200 to ~390 (measured). The filter loses and
// re-initialises the object every few frames here, and a frame that (re-)initialises takes
// Eq. (12) in one step (it keeps the RANSAC hypothesis; see SharedUpdate): with steps there
// too the NEES was ~40, but a kidnapped box was then tracked 2 cm off for 10 s.
struct WalkResult {
  double mean_ess = 0.0;
  double max_steps = 0.0;
  double mean_nees = 0.0;
};

WalkResult TrackAWalk(bool progressive) {
  const World& w = GetWorld();
  MultiModelTrackerOptions o = Options();
  o.filter.num_particles = 300;
  o.filter.progressive_correction = progressive;
  o.adapt_motion_noise = false;
  const Vector6d sigma = (Vector6d() << 0.02, 0.02, 0.0, 0.0, 0.0, 0.1).finished();
  o.filter.motion_sigma_per_sqrt_s = sigma;
  MultiModelTracker t(w.db, o);
  const Eigen::Isometry3d X_WC = RingBasePose(M_PI / 4, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Pose6 truth{0.0, 0.0, 0.0, 0.0, 0.0, 0.2};
  WalkResult r;
  const int frames = 40, first = 10;
  for (int k = 0; k < frames; ++k) {
    truth.x += sigma[0] * std::sqrt(0.2) * n(rng);
    truth.y += sigma[1] * std::sqrt(0.2) * n(rng);
    truth.gamma += sigma[5] * std::sqrt(0.2) * n(rng);
    t.Update(w.world.Observe(0, truth.ToIsometry(), X_WC, 0.2 * k, rng), X_WC);
    if (k < first) continue;
    const ModelEstimate e = t.Estimate(0);
    const Vector6d err = PoseMinus(e.mean_X_WO, truth);
    r.mean_ess += e.effective_sample_size / (frames - first);
    r.mean_nees += err.dot(e.covariance.ldlt().solve(err)) / (frames - first);
    r.max_steps = std::max(r.max_steps, static_cast<double>(t.last_correction_steps()));
  }
  return r;
}

TEST(MultiModelTracker, ProgressiveCorrectionKeepsTheSharedSampleOfAMovingObject) {
  const WalkResult one_step = TrackAWalk(false);
  const WalkResult corrected = TrackAWalk(true);
  EXPECT_EQ(one_step.max_steps, 1);
  EXPECT_GT(corrected.max_steps, 1);
  EXPECT_GT(corrected.mean_ess, 3.0 * one_step.mean_ess);
  EXPECT_GT(one_step.mean_nees, 300.0) << "one step: a covariance far smaller than the error";
  EXPECT_LT(corrected.mean_nees, one_step.mean_nees / 2.0);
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
  // Time going backwards.
  Measurement later;
  later.stamp_s = 5.0;
  t.Update(later, Eigen::Isometry3d::Identity());
  later.stamp_s = 4.0;
  EXPECT_THAT([&] { t.Update(later, Eigen::Isometry3d::Identity()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("before the previous")));
  // Priors that do not sum to 1, and an empty model set.
  std::vector<SyntheticModel> models;
  for (int i = 0; i < 4; ++i) models.push_back(w.world.model(i));
  models[0].prior = 0.4;
  const ModelDatabase bad = SyntheticWorld(models, SyntheticWorldOptions{}).BuildDatabase(Grid(), 1);
  EXPECT_THAT([&] { MultiModelTracker(bad, Options()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("priors sum to 1.15")));
  EXPECT_THAT([&] { MultiModelTracker(ModelDatabase{}, Options()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no models")));
}

// A stray match repeated in every frame of an unchanged view (a rendered static scene
// repeats its frame exactly): one measured point that looks like model 2's
// distinguishing-face feature and sits where that feature would be, seen with only
// shared faces in view of true model 0. Returns the largest probability a wrong model
// reaches over `frames` frames at 5 Hz.
double MaxWrongProbabilityWithARepeatedStrayMatch(bool evidence_weighting, int frames,
                                                  bool pose_negative_information) {
  const World& w = GetWorld();
  MultiModelTrackerOptions o = Options();
  o.evidence.enabled = evidence_weighting;
  o.pose_negative_information = pose_negative_information;
  MultiModelTracker t(w.db, o);
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d X_WC = RingBasePose(0.0, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(5);
  Measurement m = w.world.Observe(0, X_WO, X_WC, 0.0, rng);
  const ModelEntry& wrong = w.db.model(2);
  int f = 0;
  while (f < wrong.num_features() && wrong.labels[f] / 100000 != 5) ++f;  // face 3 + 2
  EXPECT_LT(f, wrong.num_features()) << "model 2 has a distinguishing-face feature";
  StereoFeature stray;
  stray.p_C = X_WC.inverse() * X_WO * wrong.points_O[f];
  stray.cov_C = w.world.PointSigma(stray.p_C).cwiseAbs2().asDiagonal();
  m.features.push_back(stray);
  cv::vconcat(m.descriptors, wrong.descriptors.row(f), m.descriptors);
  double max_wrong = 0.0;
  for (int k = 0; k < frames; ++k) {
    m.stamp_s = 0.2 * k;
    t.Update(m, X_WC);
    for (int i = 1; i < 4; ++i) max_wrong = std::max(max_wrong, t.belief().probability(i));
  }
  return max_wrong;
}

TEST(MultiModelTracker, AStrayMatchRepeatedOverFramesOfOneViewCannotIdentifyAWrongModel) {
  const bool pose_terms = MultiModelTrackerOptions{}.pose_negative_information;  // default
  const double weighted = MaxWrongProbabilityWithARepeatedStrayMatch(true, 300, pose_terms);
  const double independent = MaxWrongProbabilityWithARepeatedStrayMatch(false, 300, pose_terms);
  RecordProperty("max_wrong_weighted", std::to_string(weighted));
  RecordProperty("max_wrong_independent", std::to_string(1.0 - independent));
  EXPECT_LT(weighted, 0.95) << "60 s of one view with one stray match";
  // Counted as independent frames (Eq. 2 as written) the same stray match identifies
  // model 2: the case is one the evidence weighting has to handle.
  EXPECT_GT(independent, 0.999);
  // The same with the other choice of whether the pose update weighs the particles with
  // the detection terms.
  const double other = MaxWrongProbabilityWithARepeatedStrayMatch(true, 300, !pose_terms);
  RecordProperty("max_wrong_other_pose_terms", std::to_string(other));
  EXPECT_LT(other, 0.95);
}

}  // namespace
}  // namespace nbv
