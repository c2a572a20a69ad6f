#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/measurement.h"
#include "nbv/core/measurement_model.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/name_value.h"
#include "nbv/core/pose6.h"
#include "nbv/core/pose_algebra.h"

namespace nbv {

struct PoseFilterOptions {
  int num_particles = 500;  ///< > 0
  /// Random-walk motion model (Eq. 1 with A = identity, the paper's "simple random walk"):
  /// X_WO (+) tau with tau = (rho, theta) Gaussian in the tangent space (pose_algebra.h), per
  /// axis standard deviation per sqrt(second), (x, y, z m; rotations about W's x, y, z
  /// rad; the last is the Euler yaw gamma's increment), >= 0. With
  /// MultiModelTrackerOptions::adapt_motion_noise (the default) this is the floor under the
  /// intensity estimated from the tracked motion, so it is small: an object at rest gets
  /// little more, one an operator turns gets what the turn needs.
  /// Halved 2026-12-20 (was 0.005, 0.005, 0.002, 0.005, 0.005, 0.01), with min_step_sigma a
  /// third of what it was: at rest the prediction they add was what made the covariance
  /// 2-4 times the error's (static varied4 box, NEES 0.5 -> 1.2 with the pose exponent's 1 mm).
  Vector6d motion_sigma_per_sqrt_s =
      (Vector6d() << 0.0025, 0.0025, 0.001, 0.0025, 0.0025, 0.005).finished();
  /// Additional per-step jitter (same tangent axes and units, not scaled by time), >= 0;
  /// also the floor of the regularised resampling kernel (PoseFilter::Regularize).
  Vector6d min_step_sigma =
      (Vector6d() << 0.0003, 0.0003, 0.00015, 0.0003, 0.0003, 0.0006).finished();
  /// Spread (standard deviation per tangent axis) of the particles around a pose
  /// hypothesis, >= 0.
  Vector6d init_spread = (Vector6d() << 0.03, 0.03, 0.01, 0.03, 0.03, 0.08).finished();
  /// Resample when the effective sample size drops below this fraction of the particles.
  double resample_ess_fraction = 0.5;  ///< in (0, 1]
  /// Regularised resampling (PoseFilter::Regularize). false: plain systematic resampling,
  /// whose duplicates leave a set that collapsed onto one particle at zero spread.
  bool regularize = true;
  /// Progressive correction of Eq. (12) (progressive_correction.h): when the likelihood
  /// would leave less than correction_ess_fraction of the effective sample, apply it in up
  /// to max_correction_steps steps, each keeping that fraction, resampling and regularising
  /// between steps. false: one step, Eq. (12) as written (a set an operator turns then
  /// keeps a few particles and reports a covariance far smaller than its error).
  bool progressive_correction = true;
  double correction_ess_fraction = 0.1;  ///< in (0, 1]
  int max_correction_steps = 6;  ///< >= 1; the last step takes what is left of the exponent
  /// Re-initialise from the measurement when the filter has lost the object: its most
  /// probable particle explains fewer than lost_inlier_fraction of the matches while a
  /// RANSAC hypothesis explains at least min_hypothesis_inliers and twice as many, both
  /// counted with the frame's common translation variance (MostProbableParticleInliers).
  bool reinitialize_when_lost = true;
  double lost_inlier_fraction = 0.3;  ///< in [0, 1]
  int min_hypothesis_inliers = 5;     ///< >= 3
  int ransac_iterations = 100;        ///< > 0
  double inlier_chi2 = 11.34;         ///< Mahalanobis^2 threshold of an inlier (3 dof, 99%)

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    constexpr int kMaxInt = std::numeric_limits<int>::max();
    a->Visit(NBV_NVP(num_particles), Bounds{1, 1e7});
    a->Visit(NBV_NVP(motion_sigma_per_sqrt_s), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(min_step_sigma), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(init_spread), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(resample_ess_fraction), Bounds{kAboveZero, 1.0});
    a->Visit(NBV_NVP(regularize));
    a->Visit(NBV_NVP(progressive_correction));
    a->Visit(NBV_NVP(correction_ess_fraction), Bounds{kAboveZero, 1.0});
    a->Visit(NBV_NVP(max_correction_steps), Bounds{1, 100});
    a->Visit(NBV_NVP(reinitialize_when_lost));
    a->Visit(NBV_NVP(lost_inlier_fraction), Bounds{0.0, 1.0});
    a->Visit(NBV_NVP(min_hypothesis_inliers), Bounds{3, kMaxInt});
    a->Visit(NBV_NVP(ransac_iterations), Bounds{1, kMaxInt});
    a->Visit(NBV_NVP(inlier_chi2), Bounds{kAboveZero, kFiniteMax});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists.
  void Validate() const;
};

/// The per-model Bayes filter over the object pose X_WO (paper Eq. 11-13), a particle
/// filter. The state is the object frame O in the world W; the robot's own known motion
/// (Eq. 1's B(u)) enters through the camera pose X_WC given with each measurement, so the
/// measurement model predicts p_C = X_WC^-1 * X_WO * p_O. Owns its random engine.
class PoseFilter {
 public:
  /// Keeps a pointer to `model` (the database must outlive the filter).
  PoseFilter(const ModelEntry& model, const PoseFilterOptions& options,
             const MeasurementModelOptions& measurement_options, std::uint64_t seed);

  /// Particles X_WO (+) tau drawn with per-axis standard deviation `spread` of tau (particle 0
  /// is X_WO itself), equal weights.
  void Initialize(const Pose6& X_WO, const Vector6d& spread);
  void Initialize(const Pose6& X_WO) { Initialize(X_WO, options_.init_spread); }
  /// Initialises from the measurement (RANSAC rigid alignment of the matched points);
  /// returns false (and leaves the filter unchanged) when no hypothesis has
  /// min_hypothesis_inliers inliers.
  bool InitializeFromMeasurement(const Measurement& measurement,
                                 const std::vector<FeatureMatch>& matches,
                                 const Eigen::Isometry3d& X_WC);
  /// The same from a measurement already prepared by this filter's measurement model.
  bool InitializeFromMeasurement(const PreparedMeasurement& prepared,
                                 const Eigen::Isometry3d& X_WC);
  bool initialized() const { return initialized_; }

  /// Dynamic prediction, Eq. (11): random walk over dt_s seconds (>= 0).
  void Predict(double dt_s);
  /// Measurement update, Eq. (12), with the camera at X_WC. Returns the log marginal
  /// likelihood log p(D_k | D_1:k-1, M_i) of Eq. (10), the weighted mean of the particle
  /// likelihoods (from the unnormalised weights). An uninitialised filter first tries
  /// InitializeFromMeasurement; if that fails it returns ClutterOnlyLogLikelihood (no pose,
  /// every feature clutter) and stays uninitialised. With progressive_correction the
  /// weights take the likelihood in tempered steps when one step would leave too few
  /// particles (progressive_correction.h; the marginal is still of the predicted set).
  /// Resamples when the ESS is low.
  /// Exponents in (0, 1] (EvidenceWeightOptions; 1 is Eq. 10 and 12 as written): the
  /// particle weights take p(D_k | X)^pose_exponent, the returned marginal likelihood is
  /// that of p(D_k | X)^evidence_exponent.
  /// lost_common_variance_m2: the frame's common translation variance the lost check
  /// allows (MultiModelTracker passes pose_frame_position_sigma_m^2; 0: each point's own
  /// covariance only).
  double Update(const Measurement& measurement, const std::vector<FeatureMatch>& matches,
                const Eigen::Isometry3d& X_WC, double pose_exponent = 1.0,
                double evidence_exponent = 1.0, double lost_common_variance_m2 = 0.0);
  /// The lost check's count (reinitialize_when_lost): how many of `prepared`'s matches the
  /// most probable particle explains (MeasurementModel::CountInliers with inlier_chi2 and
  /// the common translation variance common_variance_m2), the camera at X_WC. The weighted
  /// mean, tested against the points' own covariances (as before 2026-12-20), called
  /// precise points lost whenever the mean was off by its own uncertainty or by the
  /// frame's common error. Aborts if uninitialised.
  int MostProbableParticleInliers(const PreparedMeasurement& prepared,
                                  const Eigen::Isometry3d& X_WC, double common_variance_m2) const;
  /// The lost check of reinitialize_when_lost, in two steps, the one place it is written
  /// (this filter's Update and MultiModelTracker's shared support both call them).
  /// LooksLost: `prepared` has at least min_hypothesis_inliers matches and the most
  /// probable particle explains fewer than lost_inlier_fraction of them
  /// (MostProbableParticleInliers, whose count goes to *top_inliers). Aborts if
  /// uninitialised.
  bool LooksLost(const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_WC,
                 double common_variance_m2, int* top_inliers) const;
  /// BetterHypothesis: a RANSAC hypothesis X_WO (drawn from this filter's engine) with at
  /// least min_hypothesis_inliers inliers that explains at least twice `top_inliers` of
  /// `prepared`'s matches, counted as MostProbableParticleInliers counts; empty otherwise.
  /// The particles are unchanged.
  std::optional<Eigen::Isometry3d> BetterHypothesis(const PreparedMeasurement& prepared,
                                                    const Eigen::Isometry3d& X_WC,
                                                    double common_variance_m2, int top_inliers);

  /// log p(D_k | X_p, M_i) of every particle p with the camera at X_WC, leaving the filter
  /// unchanged (the shared-support tracker weighs one particle set under every model).
  /// With `without_detection`, also each particle's value without the view table's
  /// detection terms, in the same pass (MeasurementModel::LogLikelihoodPair). Aborts if
  /// uninitialised.
  std::vector<double> ParticleLogLikelihoods(const PreparedMeasurement& prepared,
                                             const Eigen::Isometry3d& X_WC,
                                             std::vector<double>* without_detection = nullptr) const;
  /// The `without_detection` values of ParticleLogLikelihoods alone (bit for bit).
  std::vector<double> ParticleLogLikelihoodsWithoutDetection(const PreparedMeasurement& prepared,
                                                             const Eigen::Isometry3d& X_WC) const;
  /// Each particle's MeasurementModel::CommonModeMarginalLogLikelihood (common translation
  /// variance common_variance_m2, with or without the detection terms).
  std::vector<double> ParticleCommonModeMarginalLogLikelihoods(const PreparedMeasurement& prepared,
                                                               const Eigen::Isometry3d& X_WC,
                                                               double common_variance_m2,
                                                               bool with_detection) const;

  /// The weighted Karcher mean of the particles (PoseMean, from the particle of largest
  /// weight) and the covariance of their residuals X_p (-) mean in tangent coordinates
  /// (rho m, theta rad about W's axes; PoseResidualCovariance), not of Euler angles: an
  /// error to test against it (NEES) is estimate (-) truth. Abort if uninitialised.
  /// After StoreMoments() both are read from what it stored until the particle set next
  /// changes; otherwise each call computes them.
  Pose6 Mean() const;
  Matrix6d Covariance() const;
  /// Mean() and Covariance() together, the Karcher mean computed once.
  struct Moments {
    Pose6 mean;
    Matrix6d covariance;
  };
  Moments MeanAndCovariance() const;
  /// Computes MeanAndCovariance() once and keeps it for Mean(), Covariance() and
  /// MeanAndCovariance() until the particles or weights next change (Initialize, Predict,
  /// Update, SetParticles). MultiModelTracker calls it after the last change of a frame,
  /// for the frame's readers (its own view memory, the frame record, the planner).
  /// Results are bit-identical either way. No-op while uninitialised.
  void StoreMoments();
  double EffectiveSampleSize() const;
  /// The effective sample size of the last Update's posterior, before it resampled.
  double last_update_ess() const { return last_update_ess_; }
  /// The steps the last Update applied its likelihood in (PoseFilterOptions::
  /// progressive_correction; 1 when it was not needed or is off).
  int last_correction_steps() const { return last_correction_steps_; }

  const std::vector<Pose6>& particles() const { return particles_; }
  /// Normalised weights (sum 1).
  const std::vector<double>& weights() const { return weights_; }
  /// Replaces the particle set (weights are normalised). For planners and tests.
  void SetParticles(std::vector<Pose6> particles, std::vector<double> weights);

  /// Times the filter re-initialised after losing the object.
  int num_reinitializations() const { return num_reinitializations_; }
  const MeasurementModel& measurement_model() const { return measurement_model_; }
  const PoseFilterOptions& options() const { return options_; }
  std::mt19937_64& rng() { return rng_; }

  /// Systematic resampling: n indices drawn from the normalised `weights` with one uniform
  /// draw and n evenly spaced pointers (low variance; used by every resampler here).
  static std::vector<int> SystematicResample(const std::vector<double>& weights, int n,
                                             std::mt19937_64& rng);

  /// Regularised resampling (Musso et al. 2001, with Liu and West's shrinkage): moves the
  /// resampled `support` off its duplicates by a Gaussian kernel of covariance h^2 Sigma in
  /// the tangent space at the mean, Sigma the weighted covariance of (`particles`, normalised
  /// `weights`) before resampling plus options.min_step_sigma^2 (so a set that collapsed onto
  /// one particle spreads again), h = (4 / (N (d + 2)))^(1 / (d + 4)) (Silverman's rule,
  /// d = 6), each particle first shrunk towards the mean by sqrt(1 - h^2) so that mean and
  /// covariance are kept: x <- mean (+) (sqrt(1 - h^2) (x (-) mean) + h L z).
  static void Regularize(const std::vector<Pose6>& particles, const std::vector<double>& weights,
                         const PoseFilterOptions& options, std::vector<Pose6>* support,
                         std::mt19937_64& rng);

  /// The random-walk intensity of Eq. (11) (MultiModelTracker adapts it to the tracked
  /// motion). Each entry finite and >= 0.
  void set_motion_sigma_per_sqrt_s(const Vector6d& sigma);

  /// One random-walk step of `dt_s` applied to `pose` (the motion model of Predict):
  /// pose (+) tau, tau ~ N(0, diag(motion_sigma^2 dt_s + min_step_sigma^2)).
  static Pose6 RandomWalk(const Pose6& pose, double dt_s, const PoseFilterOptions& options,
                          std::mt19937_64& rng);

 private:
  // likelihood(X_CO) of every particle with the camera at X_WC; aborts naming `caller` if
  // uninitialised.
  template <typename Likelihood>
  std::vector<double> EvaluateParticles(const char* caller, const Eigen::Isometry3d& X_WC,
                                        Likelihood&& likelihood) const;
  void Resample();
  bool CheckLostAndReinitialize(const PreparedMeasurement& prepared,
                                const Eigen::Isometry3d& X_WC, double common_variance_m2);
  PoseFilterOptions options_;
  MeasurementModel measurement_model_;
  std::mt19937_64 rng_;
  bool initialized_ = false;
  int num_reinitializations_ = 0;
  double last_update_ess_ = 0.0;
  int last_correction_steps_ = 1;
  std::vector<Pose6> particles_;
  std::vector<double> weights_;
  // StoreMoments()'s MeanAndCovariance() of (particles_, weights_); empty after any
  // change of them. Set only by StoreMoments, never by a const method.
  std::optional<Moments> moments_;
};

}  // namespace nbv
