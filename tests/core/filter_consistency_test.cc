// Filter consistency on the synthetic world: the pose covariance the tracker reports covers
// the error it makes, for a static and for a moving object, when the world's errors are
// what the evidence weighting assumes: every frame's points share a common translation
// error (EvidenceWeightOptions::frame_position_sigma_m) on top of their own stereo noise.
//
// What holds today (measured, 48 NEES samples each): the mean NEES is below the upper end
// of its chi-square band (never overconfident) but also below its lower end: 2.04 for the
// static object (the random-walk floor of Eq. 11 keeps predicting motion it does not
// have) and 2.33 for the moving one (4.2 before the progressive correction of Eq. 12,
// whose collapsed particle sets under-reported the spread; 1.9 and 3.8 when the random
// walk and the errors were taken in Euler angles) (the filter re-initialises every few
// frames here, as the lost check does not know the common error). Since the motion
// estimate starts from its prior (MotionNoiseEstimatorOptions::initial_sigma_per_sqrt_s,
// 2026-12-20) the moving object's NEES is 1.44: re-initialised every few frames, the
// filter never holds an estimate over the estimator's full 1 s lag, so it keeps
// predicting with the prior's 0.2 rad per sqrt(s) of yaw against the truth's 0.05 (2.33
// with no prior). Since the pose update leaves out the view table's detection terms
// (MultiModelTrackerOptions::pose_negative_information false, 2026-12-20) it is 1.53
// static and 0.68 moving: this world draws its detections from the table itself, so
// here the terms are exact pose information, where in the rendered simulation their
// 10-degree steps pulled the yaw off (README). So the defaults are bounded from below by
// a tenth of the band's lower end, and the paper's single likelihood (the terms in the
// pose update too) by the bounds that held before: a third (static), a quarter (moving).
// Since the lost check allows the frame's common error and tests the most probable
// particle instead of the mean (MultiModelTracker::SharedInitialize, 2026-12-20) the
// moving object re-initialises in 5% of its frames instead of 64%, and its NEES is 4.44
// (5.54 with the single likelihood, inside the band), the static one's 1.69 (1.94): the
// moving object's bounds are now half the band's lower end (both likelihoods), the static
// default's a quarter, and the moving object's re-initialisations are bounded. Without the weighting (the paper's independent points) the static run's NEES is
// ~30-100, overconfident. With MultiModelTrackerOptions::pose_common_mode_marginal (the
// common error marginalised, this world's exact error model) the particle filter is
// overconfident here, 12.0 static and 17.9 moving (7.9 and 8.3 with 3000 particles; 44
// and 563 without progressive correction): its sharper rotation likelihood is more than
// 300 particles represent, which is why it is not the default. That was mostly the
// marginal's own error: taken about no shift, a common error of a few point sigmas made the
// precise points outliers and the likelihood followed them (one frame's z posterior half
// the Gaussian answer). Taken about the shift's mode (2026-12-21; the one-frame test below)
// it is 4.4 static and 10.1 moving: the moving object is still overconfident. That is the
// particle count (2026-12-21, later): with the shipped 500 particles
// (PoseFilterOptions::num_particles) instead of this test's 300 it is 4.1 static and 6.9
// moving (inside the band; per axis 0.6-1.7, z the most confident), with 1000 3.8 and 6.1;
// 300 particles whose progressive correction keeps half the sample a step
// (correction_ess_fraction 0.5, not 0.1) give 5.5 moving. With the view table's detection
// terms in the marginal (pose_negative_information) the moving object stays overconfident at
// 500 particles too (13.2).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "paper_box_world.h"

#include "nbv/core/action_space.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/pose_algebra.h"

namespace nbv {
namespace {

struct Run {
  std::vector<double> nees;  // of the true model's pose, at the sampled frames
  int reinitializations = 0;
  int frames = 0;
};

// The true model 0 on the ring's centre; the camera steps 0.2 rad round the ring per frame
// (a new view each frame, nu = 1) at 5 Hz. `object_sigma` (x, y m; yaw rad per sqrt(s)) is
// the truth's random walk. NEES samples every 50 frames after the first 50.
Run Track(std::uint64_t seed, bool evidence_weighting, double object_sigma_xy,
          double object_sigma_yaw, bool pose_negative_information) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  MultiModelTrackerOptions o;
  o.filter.num_particles = 300;
  o.seed = seed;
  o.evidence.enabled = evidence_weighting;
  o.pose_negative_information = pose_negative_information;
  // The synthetic database holds the exact model points: no model point error to add.
  o.measurement.model_point_sigma_m = 1e-4;
  MultiModelTracker t(w.db, o);
  std::mt19937_64 rng(1000 + seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double dt = 0.2, common_sigma = o.evidence.pose_frame_position_sigma_m;
  Pose6 truth{0.02, -0.01, 0.0, 0.0, 0.0, 0.3};
  Run r;
  for (int k = 0; k <= 200; ++k) {
    truth.x += object_sigma_xy * std::sqrt(dt) * n(rng);
    truth.y += object_sigma_xy * std::sqrt(dt) * n(rng);
    truth.gamma = WrapAngle(truth.gamma + object_sigma_yaw * std::sqrt(dt) * n(rng));
    const Eigen::Isometry3d X_WC = RingBasePose(0.2 * k, 1.0) * DefaultRingCameraMount();
    Measurement m = w.world.Observe(0, truth.ToIsometry(), X_WC, dt * k, rng);
    const Eigen::Vector3d common(common_sigma * n(rng), common_sigma * n(rng), common_sigma * n(rng));
    for (StereoFeature& f : m.features) f.p_C += common;
    t.Update(m, X_WC);
    if (k >= 50 && k % 50 == 0) {
      const ModelEstimate e = t.Estimate(0);
      const Vector6d err = PoseMinus(e.mean_X_WO, truth);
      r.nees.push_back(err.dot(e.covariance.ldlt().solve(err)));
    }
    ++r.frames;
  }
  r.reinitializations = t.num_shared_reinitializations();
  return r;
}

// The mean NEES over 12 seeds; `reinitialized_fraction` (if given) gets the share of frames
// in which the support was re-initialised after being lost.
double MeanNees(bool evidence_weighting, double sigma_xy, double sigma_yaw,
                bool pose_negative_information = MultiModelTrackerOptions{}.pose_negative_information,
                double* reinitialized_fraction = nullptr) {
  double sum = 0.0;
  int count = 0, reinitializations = 0, frames = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Run r = Track(seed, evidence_weighting, sigma_xy, sigma_yaw, pose_negative_information);
    for (double v : r.nees) {
      sum += v;
      ++count;
    }
    reinitializations += r.reinitializations;
    frames += r.frames;
  }
  EXPECT_EQ(count, 48);
  if (reinitialized_fraction != nullptr) *reinitialized_fraction = double(reinitializations) / frames;
  return sum / count;
}

// Two-sided 95% band of the mean of 48 chi-square(6) samples, chi2inv(0.025 | 0.975, 288) / 48,
// from scipy.stats.chi2.ppf (SciPy 1.10.1).
constexpr double kBandLow = 5.060059216577727;
constexpr double kBandHigh = 7.018830687522367;

TEST(FilterConsistency, StaticObjectIsNotOverconfident) {
  const double nees = MeanNees(true, 0.0, 0.0);
  RecordProperty("mean_nees", std::to_string(nees));
  EXPECT_LT(nees, kBandHigh) << "overconfident";
  EXPECT_GT(nees, kBandLow / 4.0) << "more than 4x too cautious";
  const double single = MeanNees(true, 0.0, 0.0, /*pose_negative_information=*/true);
  RecordProperty("mean_nees_single_likelihood", std::to_string(single));
  EXPECT_LT(single, kBandHigh) << "overconfident";
  EXPECT_GT(single, kBandLow / 3.0) << "more than 3x too cautious";
  EXPECT_GT(MeanNees(false, 0.0, 0.0), 3.0 * kBandHigh) << "independent points: overconfident";
}

TEST(FilterConsistency, MovingObjectIsNotOverconfident) {
  double reinitialized = 0.0;
  const double nees =
      MeanNees(true, 0.01, 0.05, MultiModelTrackerOptions{}.pose_negative_information, &reinitialized);
  RecordProperty("mean_nees", std::to_string(nees));
  RecordProperty("reinitialized_fraction", std::to_string(reinitialized));
  EXPECT_LT(nees, kBandHigh) << "overconfident";
  EXPECT_GT(nees, kBandLow / 2.0) << "more than 2x too cautious";
  // A tracked object is not lost: the common error and the filter's own uncertainty do not
  // make the lost check fire (it did in 64% of the frames before).
  EXPECT_LT(reinitialized, 0.10) << "re-initialised in that share of the frames";
  const double single = MeanNees(true, 0.01, 0.05, /*pose_negative_information=*/true);
  RecordProperty("mean_nees_single_likelihood", std::to_string(single));
  EXPECT_LT(single, kBandHigh) << "overconfident";
  EXPECT_GT(single, kBandLow / 2.0) << "more than 2x too cautious";
}


// One frame's pose update with the common error marginalised
// (MultiModelTrackerOptions::pose_common_mode_marginal) against the Gaussian answer: a set
// drawn from a known Gaussian prior about the truth (z sd 2 mm; the other axes nearly
// fixed, or spread too), one frame whose points share a 2 mm common error, no motion. The
// frame carries 1/sigma^2 of z information (sigma the common error; the points' own share is
// negligible), so z's posterior variance is 1 / (1/4 + 1/4) = 2 mm^2 whatever the data, and
// the error of the posterior mean has that variance too. Measured 2026-12-21: 2.01 / 2.05
// mm^2 (40 seeds); before the marginal was taken about the shift's mode it was 1.04 / 1.33
// with errors of 3.9 / 3.0 mm^2 (every precise point an outlier about no shift, so the
// likelihood followed the points as if their shift were the pose's).
TEST(FilterConsistency, CommonModeMarginalUpdateOfOneFrameIsTheGaussianPosterior) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  for (int variant = 0; variant < 2; ++variant) {
    double sum_var = 0.0, sum_err2 = 0.0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 24; ++seed) {
      MultiModelTrackerOptions o;
      o.filter.num_particles = 2000;
      o.seed = seed;
      o.measurement.model_point_sigma_m = 1e-4;
      o.pose_common_mode_marginal = true;
      o.adapt_motion_noise = false;
      o.filter.reinitialize_when_lost = false;
      o.filter.motion_sigma_per_sqrt_s.setZero();
      o.filter.min_step_sigma.setConstant(1e-7);
      MultiModelTracker t(w.db, o);
      std::mt19937_64 rng(1000 + seed);
      std::normal_distribution<double> normal(0.0, 1.0);
      const double common_sigma = o.evidence.pose_frame_position_sigma_m;
      const Pose6 truth{0.02, -0.01, 0.0, 0.0, 0.0, 0.3};
      auto update = [&](int k) {
        const Eigen::Isometry3d X_WC = RingBasePose(0.2 * k, 1.0) * DefaultRingCameraMount();
        Measurement m = w.world.Observe(0, truth.ToIsometry(), X_WC, 0.2 * k, rng);
        const Eigen::Vector3d common(common_sigma * normal(rng), common_sigma * normal(rng),
                                     common_sigma * normal(rng));
        for (StereoFeature& f : m.features) f.p_C += common;
        t.Update(m, X_WC);
      };
      update(0);  // initialises the support; then it is replaced by the prior below
      Vector6d sd;
      if (variant == 0) sd << 1e-6, 1e-6, 0.002, 1e-6, 1e-6, 1e-6;
      if (variant == 1) sd << 0.002, 0.002, 0.002, 0.003, 0.003, 0.01;
      // The prior's centre is itself a draw from the prior about the truth.
      Vector6d offset;
      for (int j = 0; j < 6; ++j) offset[j] = sd[j] * normal(rng);
      const Pose6 centre = PosePlus(truth, offset);
      std::vector<Pose6> particles(o.filter.num_particles);
      for (Pose6& p : particles) {
        Vector6d tau;
        for (int j = 0; j < 6; ++j) tau[j] = sd[j] * normal(rng);
        p = PosePlus(centre, tau);
      }
      const std::vector<double> uniform(particles.size(), 1.0);
      for (int i = 0; i < t.num_models(); ++i) t.mutable_filter(i).SetParticles(particles, uniform);
      update(1);
      const ModelEstimate e = t.Estimate(0);
      const Vector6d err = PoseMinus(e.mean_X_WO, truth);
      sum_var += e.covariance(2, 2);
      sum_err2 += err[2] * err[2];
      ++n;
    }
    const double var_mm2 = 1e6 * sum_var / n, err2_mm2 = 1e6 * sum_err2 / n;
    RecordProperty("posterior_var_z_mm2_" + std::to_string(variant), std::to_string(var_mm2));
    RecordProperty("err2_z_mm2_" + std::to_string(variant), std::to_string(err2_mm2));
    EXPECT_NEAR(var_mm2, 2.0, 0.2) << "variant " << variant;
    // The mean of 24 chi-square(1) samples is within [0.52, 1.64] 95% of the time.
    EXPECT_GT(err2_mm2 / var_mm2, 0.45) << "variant " << variant;
    EXPECT_LT(err2_mm2 / var_mm2, 1.8) << "variant " << variant;
  }
}

// The frame that initialises the support (MultiModelTrackerOptions::laplace_initial_proposal):
// Eq. (12) on the spread's draws in one step leaves the weight on a few particles, the
// RANSAC hypothesis and its nearest, when the likelihood is much narrower than the spread;
// the set then reports a covariance of ~0 whatever its error. The first frame's NEES over 48
// seeds, a static truth seen with a common error, and the mean effective sample fraction.
// Measured 2026-12-21 (300 particles): with the marginal (its likelihood the sharper) one step
// gives NEES 11062 at an ESS fraction of 0.002, the Laplace proposal 6.35 at 0.987 (in the
// band); with the exponent (the default, flatter) 0.49 at 0.041 and 2.74 at 0.146. In the
// rendered paper_box4 the exponent's one step collapsed too: box2's yaw sd 0.4-0.6 mrad after
// the first frame against an error of 5-18 mrad.
double FirstFrameMeanNees(bool laplace, bool marginal, double* mean_ess_fraction = nullptr) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  double sum = 0.0, sum_ess = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 48; ++seed) {
    MultiModelTrackerOptions o;
    o.seed = seed;
    o.measurement.model_point_sigma_m = 1e-4;
    o.laplace_initial_proposal = laplace;
    o.pose_common_mode_marginal = marginal;
    MultiModelTracker t(w.db, o);
    std::mt19937_64 rng(1000 + seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double common_sigma = o.evidence.pose_frame_position_sigma_m;
    const Pose6 truth{0.02, -0.01, 0.0, 0.0, 0.0, 0.3};
    const Eigen::Isometry3d X_WC = RingBasePose(0.1 * static_cast<double>(seed), 1.0) *
                                   DefaultRingCameraMount();
    Measurement m = w.world.Observe(0, truth.ToIsometry(), X_WC, 0.0, rng);
    const Eigen::Vector3d common(common_sigma * normal(rng), common_sigma * normal(rng),
                                 common_sigma * normal(rng));
    for (StereoFeature& f : m.features) f.p_C += common;
    t.Update(m, X_WC);
    const ModelEstimate e = t.Estimate(0);
    if (!e.initialized) continue;
    const Vector6d err = PoseMinus(e.mean_X_WO, truth);
    sum += err.dot(e.covariance.ldlt().solve(err));
    sum_ess += e.effective_sample_size / o.filter.num_particles;
    ++n;
  }
  EXPECT_EQ(n, 48);
  if (mean_ess_fraction != nullptr) *mean_ess_fraction = sum_ess / n;
  return sum / n;
}

TEST(FilterConsistency, TheFirstFrameReportsACovarianceThatCoversItsError) {
  double ess = 0.0, ess_marginal = 0.0, ess_marginal_one_step = 0.0;
  const double nees = FirstFrameMeanNees(true, false, &ess);
  const double marginal = FirstFrameMeanNees(true, true, &ess_marginal);
  const double marginal_one_step = FirstFrameMeanNees(false, true, &ess_marginal_one_step);
  RecordProperty("first_frame_nees", std::to_string(nees));
  RecordProperty("first_frame_nees_marginal", std::to_string(marginal));
  RecordProperty("first_frame_nees_marginal_one_step", std::to_string(marginal_one_step));
  EXPECT_LT(nees, kBandHigh) << "overconfident";
  EXPECT_GT(nees, kBandLow / 4.0) << "more than 4x too cautious";
  EXPECT_LT(marginal, kBandHigh) << "overconfident (the marginal)";
  EXPECT_GT(marginal, kBandLow / 2.0) << "more than 2x too cautious (the marginal)";
  EXPECT_GT(ess_marginal, 0.5) << "the proposal is not the marginal's posterior";
  // Without the proposal the marginal's first frame is the collapsed set.
  EXPECT_GT(marginal_one_step, 10.0 * kBandHigh);
  EXPECT_LT(ess_marginal_one_step, 0.05);
}

}  // namespace
}  // namespace nbv
