#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/evidence_weight.h"
#include "nbv/core/measurement.h"
#include "nbv/core/model_belief.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/motion_noise_estimator.h"
#include "nbv/core/name_value.h"
#include "nbv/core/pose_filter.h"

namespace nbv {

struct MultiModelTrackerOptions {
  PoseFilterOptions filter;
  MeasurementModelOptions measurement;
  ModelMatcherOptions matcher;
  /// How much independent evidence a frame carries (the exponent tau_k of each frame's
  /// likelihood in Eq. 10 and 12); see EvidenceWeightOptions.
  EvidenceWeightOptions evidence;
  /// Eq. (11)'s random-walk intensity estimated from the tracked motion (see
  /// MotionNoiseEstimator): the filters and the planner predict with
  /// max(filter.motion_sigma_per_sqrt_s, estimate). false: the configured value only.
  bool adapt_motion_noise = true;
  MotionNoiseEstimatorOptions motion_noise;
  /// ModelBelief floor, in [0, 1 / num_models). 0 (default): Eq. (7) as written. A floor
  /// lets a model come back after evidence against it turned out wrong, but it also caps
  /// what an identification is worth: with 1e-9 (20.7 nats) single grazing views of the
  /// distinguishing face, each worth 12-60 nats against the true model (a corner feature
  /// that looks alike on two models' faces), flipped paper_box4's identified box2 to
  /// box3 and back several times a run.
  double probability_floor = 0.0;
  std::uint64_t seed = 1;           ///< seeds every filter's engine
  /// Common random numbers: every model's filter gets the same seed, so models that see
  /// identical evidence (shared faces) draw identical particles and stay exactly equally
  /// likely instead of drifting apart by particle noise. false: seed + model index.
  bool common_random_numbers = true;
  /// Shared support: every model's belief bel_k,i is a weighting of ONE particle set
  /// (predicted once per frame, resampled from the defensive mixture of the models'
  /// beliefs), so Eq. (10)'s marginal likelihoods of models that share every feature seen
  /// are equal exactly, not up to each filter's particle noise (with ~100 matched SIFT
  /// points a few millimetres of pose noise are tens of nats). Each bel_k,i is still the
  /// Bayes filter of Eq. (11)-(12); only its sample support is common. false: one
  /// independent particle filter per model (PoseFilter::Predict / Update).
  bool shared_support = true;
  /// Identity-consistent matching (ModelMatcher::UseIdentities with the database's
  /// feature identities): a measured feature on a shared face matches every model that
  /// has that face, or none. false: each model matched on its own (the ratio test then
  /// depends on each model's other features).
  bool identity_matching = true;
  /// Whether the pose update (Eq. 12, and its progressive correction) weighs the particles
  /// with the view table's detection terms too (MeasurementModelOptions::
  /// negative_information), as the evidence (Eq. 10) does. false (the default; shared
  /// support only): the particles are weighted with the likelihood without them, the
  /// evidence keeps them. The table's detection probabilities are those of the nearest
  /// 10-degree view bin, a step function of the pose (blending the two nearest bins
  /// linearly, tried 2026-12-20, left paper_box4's yaw error at 18.7 mrad RMS): as a pose
  /// likelihood they pulled the yaw off, 19.4 mrad RMS on paper_box4 against 6.5 without,
  /// and at rest 15 against 3.5 (varied4, static). true: the paper's single likelihood.
  bool pose_negative_information = false;
  /// How the pose update (Eq. 12) treats the frame's common translation error
  /// (EvidenceWeightOptions::pose_frame_position_sigma_m). false (the default): the power
  /// likelihood p(D_k | X)^kappa_k, which flattens every direction of the pose alike.
  /// true (shared support only): the likelihood with the common error marginalised
  /// (MeasurementModel::CommonModeMarginalLogLikelihood), exponent 1, which flattens only
  /// what a common shift of the points can explain and keeps the rotation the points'
  /// spread gives. Measured 2026-12-20 (README): in the rendered simulation it halves the
  /// pose error and brings the NEES towards its band (paper_box4 1.1 -> 2.6, yaw error
  /// 7.7 -> 3.3 mrad RMS), but on the synthetic world, whose errors are exactly this
  /// model's, the particle filter is then overconfident (filter_consistency_test's static
  /// and moving object: NEES 12 and 18 against a band of 5.1-7.0; 7.9 and 8.3 with 3000
  /// particles), where with kappa it is cautious; so it is not the default. Since the
  /// marginal is taken about the common shift's mode (MeasurementModel::
  /// CommonModeMarginalLogLikelihood, 2026-12-21) one frame's update is the Gaussian
  /// posterior (tested) and the synthetic world's NEES is 4.4 static and 10.1 moving: the
  /// moving object is still overconfident. Where the
  /// excess is (2026-12-21, 192 samples each): per axis its error is 0.8-1.2 of the sd it
  /// reports at rest, but along the reported covariance's smallest eigen-direction (80% the
  /// world's z) the mean squared error is 5-7 times the eigenvalue (5.3 with 600
  /// particles); neither shrinking the resampling kernel's covariance (OAS), three times
  /// min_step_sigma, 20 correction steps at an ESS fraction of 0.3, resampling every frame,
  /// nor z's floor raised to x's brought it near 1 (3.6-6.3 at rest). With the shipped 500
  /// particles instead of the test's 300 the synthetic NEES is 4.1 static and 6.9 moving,
  /// inside the band (2026-12-21, later); what keeps it from being the default now is the
  /// rendered varied4 set with the adversarial operator, where it needed 7.12 decisions to
  /// identify against 5.97 and let a wrong model reach 0.916 against 0.718 (README, "The
  /// marginal, cheaper, and why it is still not the default").
  bool pose_common_mode_marginal = false;
  /// Shared support: a matched term that several models share (the same measured feature
  /// on a shared face, SharedTermLikelihoods) is evaluated once per particle and added to
  /// each of them, instead of once per model. The same likelihoods up to the order of
  /// summation (1e-12 relative, tested); false: every model's terms on their own
  /// (PoseFilter::ParticleLogLikelihoods), the reference.
  bool share_identical_terms = true;
  /// Shared support: the frame that (re-)initialises the support weighs a support redrawn
  /// from Laplace's approximation of the hypothesis model's posterior (laplace_proposal.h:
  /// the spread PoseFilterOptions::init_spread about the RANSAC hypothesis as the prior, the
  /// pose update's likelihood to its exponent, curvature by central differences), each
  /// model's weights prior / proposal times its likelihood (importance sampling); the
  /// frame's evidence (Eq. 10) stays that of the spread. Eq. (12) on the spread itself in
  /// one step (false, as before 2026-12-21) leaves the weight on the hypothesis particle
  /// alone (a likelihood of 200 points is far narrower than the spread's draws in 6-D):
  /// after paper_box4's first frame box2 reported a yaw sd of 0.4-0.6 mrad with an error
  /// of 5-18 mrad, one frame of NEES in the thousands. When the approximation does not
  /// exist (not positive definite) the one-step update stays.
  bool laplace_initial_proposal = true;

  /// The fields, the parts' own, and their ranges (name_value.h).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(filter));
    a->Visit(NBV_NVP(measurement));
    a->Visit(NBV_NVP(matcher));
    a->Visit(NBV_NVP(evidence));
    a->Visit(NBV_NVP(adapt_motion_noise));
    a->Visit(NBV_NVP(motion_noise));
    a->Visit(NBV_NVP(probability_floor), Bounds{0.0, 0.1});
    a->Visit(NBV_NVP(seed));
    a->Visit(NBV_NVP(common_random_numbers));
    a->Visit(NBV_NVP(shared_support));
    a->Visit(NBV_NVP(identity_matching));
    a->Visit(NBV_NVP(pose_negative_information));
    a->Visit(NBV_NVP(pose_common_mode_marginal));
    a->Visit(NBV_NVP(share_identical_terms));
    a->Visit(NBV_NVP(laplace_initial_proposal));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists (the parts' included) or a part's Validate failure.
  void Validate() const;
};

/// What Fig. 2 plots for one model at one time: its pose estimate and probability.
struct ModelEstimate {
  bool initialized = false;
  Pose6 mean_X_WO;                                ///< weighted Karcher mean (PoseMean)
  Matrix6d covariance = Matrix6d::Zero();         ///< of X_p (-) mean, tangent coordinates
  double probability = 0.0;                       ///< p_k,i
  double log_likelihood = 0.0;                    ///< last log p(D_k | D_1:k-1, M_i)
  int num_matches = 0;                            ///< matches in the last measurement
  /// 1 / sum w^2 of the posterior weights of the last update, before any resampling (after
  /// resampling it is N again and says nothing of how many particles carried the update).
  double effective_sample_size = 0.0;
};

/// The recognition state the planner works on: one PoseFilter per model (Eq. 11-13) and
/// the model probabilities (Eq. 7). Update() is the body of F1 (calcCurrentEntropy).
class MultiModelTracker {
 public:
  /// Keeps a reference to `database` (must outlive the tracker). Throws
  /// std::invalid_argument for an invalid database or options.
  MultiModelTracker(const ModelDatabase& database, const MultiModelTrackerOptions& options);

  /// F1 for measurement D_k taken with the camera at X_WC at time D_k.stamp_s: matches the
  /// descriptors to every model, predicts each filter by the time since the last update
  /// (line 3), updates it (line 4), takes its marginal likelihood (line 5) into the model
  /// probabilities (line 6). Returns H_k (bits). Throws std::invalid_argument when the
  /// stamp goes backwards or the measurement is malformed.
  double Update(const Measurement& measurement, const Eigen::Isometry3d& X_WC);
  /// The same with matches already computed (matches[i] for model i).
  double Update(const Measurement& measurement,
                const std::vector<std::vector<FeatureMatch>>& matches,
                const Eigen::Isometry3d& X_WC);

  int num_models() const { return database_->num_models(); }
  const ModelDatabase& database() const { return *database_; }
  const ModelBelief& belief() const { return belief_; }
  double entropy_bits() const { return belief_.EntropyBits(); }
  const PoseFilter& filter(int model) const;
  PoseFilter& mutable_filter(int model);
  ModelEstimate Estimate(int model) const;
  const ModelMatcher& matcher() const { return matcher_; }
  const MultiModelTrackerOptions& options() const { return options_; }
  /// Times the shared particle set was re-initialised after losing the object.
  int num_shared_reinitializations() const { return num_shared_reinitializations_; }
  /// Times the pose belief was re-initialised after losing the object (the lost check of
  /// PoseFilterOptions::reinitialize_when_lost): num_shared_reinitializations() with
  /// shared support, else the sum of the models' PoseFilter::num_reinitializations().
  int num_reinitializations() const;
  /// Time of the last update (s); negative before the first.
  double last_stamp_s() const { return last_stamp_s_; }
  /// The last frame's evidence exponent tau_k = kappa_k * nu_k and its two factors.
  double last_evidence_exponent() const { return last_evidence_kappa_ * last_nu_; }
  /// The pose update's exponent (Eq. 12), from pose_frame_position_sigma_m.
  double last_common_mode_exponent() const { return last_kappa_; }
  double last_view_novelty() const { return last_nu_; }
  /// The random-walk standard deviations the filters predict with now.
  const Vector6d& motion_sigma_per_sqrt_s() const {
    return filters_[0].options().motion_sigma_per_sqrt_s;
  }
  int num_updates() const { return num_updates_; }
  /// Per model, the last frame's detection terms (the view table's hits and misses, Eq. 2's
  /// log P_d and log(1 - P_d)) in its evidence: tau times their mean under the model's
  /// predicted weights, sum_p w_p (log p(D | X_p) - the same without them). A diagnostic of
  /// how much of a frame's evidence the table's detection probabilities carry; NaN without
  /// shared support, with pose_negative_information, or before the object is found (0
  /// without detection terms).
  const std::vector<double>& last_detection_log_likelihoods() const {
    return last_detection_log_likelihoods_;
  }
  /// The steps the last update applied its likelihood in (PoseFilterOptions::
  /// progressive_correction; 1 when it was not needed or is off).
  int last_correction_steps() const {
    return options_.shared_support ? last_correction_steps_ : filters_[0].last_correction_steps();
  }

 private:
  const ModelDatabase* database_;
  MultiModelTrackerOptions options_;
  ModelMatcher matcher_;
  ModelBelief belief_;
  std::vector<PoseFilter> filters_;
  // !options_.pose_negative_information (and the measurement model has detection terms):
  // the shared support's pose update weighs with each model's likelihood without them.
  bool split_pose_likelihood_ = false;
  // SharedTermLikelihoods::TermClasses of the filters' models (share_identical_terms with
  // shared support; empty otherwise).
  std::vector<std::vector<int>> term_classes_;
  // The filters' measurement models, in model order.
  std::vector<const MeasurementModel*> MeasurementModels() const;
  std::vector<double> last_log_likelihoods_;
  std::vector<double> last_detection_log_likelihoods_;
  std::vector<int> last_num_matches_;
  std::vector<double> last_ess_;
  double last_stamp_s_ = -1.0;
  int num_updates_ = 0;

  // Evidence weighting (options_.evidence) and motion noise (options_.adapt_motion_noise).
  double EvidenceExponent(const Measurement& measurement,
                          const std::vector<std::vector<FeatureMatch>>& matches,
                          const Eigen::Isometry3d& X_WC);
  void RememberView(const Eigen::Isometry3d& X_WC);
  void AdaptMotionNoise(double stamp_s, const Pose6& X_WO, const Vector6d& variance);
  // The filters' random-walk intensity: max(configured floor, the estimator's).
  void ApplyMotionNoise();
  // The variance (m^2) of the frame's common translation error as the pose update and
  // the lost check take it: pose_frame_position_sigma_m squared.
  double PoseCommonVariance() const {
    return options_.evidence.pose_frame_position_sigma_m *
           options_.evidence.pose_frame_position_sigma_m;
  }
  double last_kappa_ = 1.0;           // Eq. (12)'s
  double last_evidence_kappa_ = 1.0;  // the kappa in Eq. (10)'s tau
  double last_nu_ = 1.0;
  // The most probable model's pose estimate after the last update and the camera pose
  // then (empty while that model has no pose): nu compares the view from X_WC now with it.
  std::optional<Pose6> last_X_WO_;
  Vector6d last_X_WO_variance_ = Vector6d::Zero();  // its covariance's diagonal
  Eigen::Isometry3d last_X_WC_ = Eigen::Isometry3d::Identity();
  MotionNoiseEstimator motion_noise_;

  // Shared support (options_.shared_support).
  std::vector<double> SharedUpdate(const Measurement& measurement,
                                   const std::vector<std::vector<FeatureMatch>>& matches,
                                   const Eigen::Isometry3d& X_WC, double dt_s, double kappa,
                                   double tau);
  bool SharedInitialize(const Measurement& measurement,
                        const std::vector<std::vector<FeatureMatch>>& matches,
                        const Eigen::Isometry3d& X_WC, bool only_if_lost);
  // The defensive mixture's coefficients for model probabilities `probability`.
  std::vector<double> MixtureCoefficients(const std::vector<double>& probability) const;
  // Resamples the support from the defensive mixture when its ESS is low (end of a frame).
  void SharedResample();
  // Resamples the support from the mixture with coefficients c and regularises it; each
  // model's weights become bel_i / q at the draws.
  void ResampleSupport(const std::vector<double>& c);
  int last_correction_steps_ = 1;
  std::mt19937_64 shared_rng_;
  bool shared_initialized_ = false;
  // The model whose matches gave the last (re-)initialisation's hypothesis, and that
  // hypothesis (the prior's mean of laplace_initial_proposal).
  int hypothesis_model_ = 0;
  Pose6 hypothesis_;
  int num_shared_reinitializations_ = 0;
};

}  // namespace nbv
