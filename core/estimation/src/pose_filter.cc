#include "nbv/core/pose_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/model_belief.h"
#include "nbv/core/progressive_correction.h"
#include "rigid_alignment.h"

namespace nbv {
namespace {

void CheckVector(const char* field, const Vector6d& v) {
  for (int k = 0; k < 6; ++k) {
    if (!(v[k] >= 0.0) || !std::isfinite(v[k])) {
      std::ostringstream os;
      os << "PoseFilterOptions." << field << "[" << k << "] = " << v[k]
         << ": must be finite and >= 0";
      throw std::invalid_argument(os.str());
    }
  }
}

// p (+) tau with tau drawn from N(0, diag(sigma^2)) in the tangent space.
Pose6 AddNoise(const Pose6& p, const Vector6d& sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6d tau;
  for (int k = 0; k < 6; ++k) tau[k] = sigma[k] * n(rng);
  return PosePlus(p, tau);
}

}  // namespace

void PoseFilterOptions::Validate() const { ThrowUnlessInBounds(*this, "PoseFilterOptions."); }

PoseFilter::PoseFilter(const ModelEntry& model, const PoseFilterOptions& options,
                       const MeasurementModelOptions& measurement_options, std::uint64_t seed)
    : options_(options),
      measurement_model_(model, measurement_options),
      rng_(seed) {
  options_.Validate();
}

void PoseFilter::Initialize(const Pose6& X_WO, const Vector6d& spread) {
  if (!X_WO.ToVector().allFinite()) {
    throw std::invalid_argument("PoseFilter::Initialize: pose is not finite: " + X_WO.ToString());
  }
  CheckVector("(Initialize) spread", spread);
  moments_.reset();
  particles_.resize(options_.num_particles);
  weights_.assign(options_.num_particles, 1.0 / options_.num_particles);
  for (Pose6& p : particles_) p = AddNoise(X_WO, spread, rng_);
  // The hypothesis itself is kept as one particle: in 6-D a few hundred particles rarely
  // land as close to it as a good hypothesis already is.
  particles_[0] = Pose6::FromIsometry(X_WO.ToIsometry());
  initialized_ = true;
}

bool PoseFilter::InitializeFromMeasurement(const Measurement& measurement,
                                           const std::vector<FeatureMatch>& matches,
                                           const Eigen::Isometry3d& X_WC) {
  return InitializeFromMeasurement(measurement_model_.Prepare(measurement, matches), X_WC);
}

bool PoseFilter::InitializeFromMeasurement(const PreparedMeasurement& prepared,
                                           const Eigen::Isometry3d& X_WC) {
  const auto hyp = internal::RansacAlign(measurement_model_, prepared, X_WC,
                                         options_.ransac_iterations, options_.inlier_chi2, rng_);
  if (!hyp || hyp->num_inliers < options_.min_hypothesis_inliers) return false;
  Initialize(Pose6::FromIsometry(hyp->X_WO), options_.init_spread);
  return true;
}

void PoseFilter::set_motion_sigma_per_sqrt_s(const Vector6d& sigma) {
  CheckVector("motion_sigma_per_sqrt_s", sigma);
  options_.motion_sigma_per_sqrt_s = sigma;
}

void PoseFilter::Regularize(const std::vector<Pose6>& particles, const std::vector<double>& weights,
                            const PoseFilterOptions& options, std::vector<Pose6>* support,
                            std::mt19937_64& rng) {
  if (!options.regularize || particles.empty() || support->empty()) return;
  NBV_DEMAND(particles.size() == weights.size(), "Regularize: particles and weights differ in size");
  // Weighted mean and covariance before resampling.
  const Pose6 mean = PoseMean(particles, weights);
  Matrix6d cov = PoseResidualCovariance(particles, weights, mean);
  cov += options.min_step_sigma.cwiseAbs2().asDiagonal();
  const Eigen::LLT<Matrix6d> llt(cov);
  if (llt.info() != Eigen::Success) return;
  const Matrix6d L = llt.matrixL();
  const double N = static_cast<double>(support->size());
  const double h = std::pow(4.0 / (N * 8.0), 1.0 / 10.0);
  const double a = std::sqrt(1.0 - h * h);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Isometry3d X_mean = mean.ToIsometry();
  for (Pose6& x : *support) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z[k] = normal(rng);
    x = Pose6::FromIsometry(PosePlus(X_mean, a * PoseMinus(x.ToIsometry(), X_mean) + h * (L * z)));
  }
}

Pose6 PoseFilter::RandomWalk(const Pose6& pose, double dt_s, const PoseFilterOptions& options,
                             std::mt19937_64& rng) {
  const Vector6d sigma = (options.motion_sigma_per_sqrt_s.cwiseAbs2() * dt_s +
                          options.min_step_sigma.cwiseAbs2())
                             .cwiseSqrt();
  return AddNoise(pose, sigma, rng);
}

void PoseFilter::Predict(double dt_s) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("PoseFilter::Predict: dt_s = " + std::to_string(dt_s) +
                                ", must be finite and >= 0");
  }
  if (!initialized_) return;
  moments_.reset();
  const Vector6d sigma = (options_.motion_sigma_per_sqrt_s.cwiseAbs2() * dt_s +
                          options_.min_step_sigma.cwiseAbs2())
                             .cwiseSqrt();
  for (Pose6& p : particles_) p = AddNoise(p, sigma, rng_);
}

double PoseFilter::Update(const Measurement& measurement,
                          const std::vector<FeatureMatch>& matches,
                          const Eigen::Isometry3d& X_WC, double pose_exponent,
                          double evidence_exponent, double lost_common_variance_m2) {
  for (double e : {pose_exponent, evidence_exponent}) {
    if (!(e > 0.0 && e <= 1.0)) {
      throw std::invalid_argument("PoseFilter::Update: exponent " + std::to_string(e) +
                                  ", must be in (0, 1]");
    }
  }
  const double kappa = pose_exponent, tau = evidence_exponent;
  if (!X_WC.matrix().allFinite()) {
    throw std::invalid_argument("PoseFilter::Update: X_WC is not finite");
  }
  const PreparedMeasurement prepared = measurement_model_.Prepare(measurement, matches);
  moments_.reset();
  // A set (re-)initialised in this update takes Eq. (12) in one step: correcting in steps
  // would resample away the hypothesis it keeps as one particle (see MultiModelTracker).
  bool initialized_now = !initialized_;
  if (!initialized_ && !InitializeFromMeasurement(prepared, X_WC)) {
    return tau * measurement_model_.ClutterOnlyLogLikelihood(prepared);
  }
  const int n = static_cast<int>(particles_.size());
  // Eq. (12) with exponent kappa for the weights, Eq. (10) with tau for the marginal:
  // p(D_k | D_1:k-1, M_i) = sum_p w_p p(D_k | X_p)^tau with normalised prior weights.
  std::vector<double> ll = ParticleLogLikelihoods(prepared, X_WC);
  std::vector<double> log_prior(n);
  for (int i = 0; i < n; ++i) log_prior[i] = std::log(weights_[i]);
  auto log_sum = [&](double exponent) {
    std::vector<double> log_w(n);
    for (int i = 0; i < n; ++i) log_w[i] = log_prior[i] + exponent * ll[i];
    return LogSumExp(log_w);
  };
  double log_marginal = log_sum(tau);
  weights_ = TemperedWeights(log_prior, ll, kappa);
  if (options_.reinitialize_when_lost &&
      CheckLostAndReinitialize(prepared, X_WC, lost_common_variance_m2)) {
    // Re-initialised: the evidence of this frame under the new (uniform) particle set.
    ll = ParticleLogLikelihoods(prepared, X_WC);
    log_prior.assign(n, -std::log(static_cast<double>(n)));
    log_marginal = log_sum(tau);
    weights_ = TemperedWeights(log_prior, ll, kappa);
    initialized_now = true;
  }
  // Eq. (12) in steps (progressive_correction.h) when one step leaves too few particles;
  // the marginal above is of the predicted set and stays.
  last_correction_steps_ = 1;
  if (options_.progressive_correction && !initialized_now) {
    std::vector<std::vector<double>> log_priors = {std::move(log_prior)}, lls = {std::move(ll)};
    last_correction_steps_ = RunProgressiveCorrection(
        &log_priors, &lls, {1.0}, kappa, options_.max_correction_steps,
        options_.correction_ess_fraction,
        [&](double phi) { weights_ = TemperedWeights(log_priors[0], lls[0], phi); },
        [&] {
          Resample();
          log_priors[0].assign(n, -std::log(static_cast<double>(n)));
          lls[0] = ParticleLogLikelihoods(prepared, X_WC);
        });
  }
  last_update_ess_ = EffectiveSampleSize();
  if (last_update_ess_ < options_.resample_ess_fraction * n) Resample();
  return log_marginal;
}

std::vector<double> PoseFilter::ParticleLogLikelihoods(const PreparedMeasurement& prepared,
                                                       const Eigen::Isometry3d& X_WC,
                                                       std::vector<double>* without_detection) const {
  NBV_DEMAND(initialized_, "PoseFilter::ParticleLogLikelihoods on an uninitialised filter");
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<double> ll(particles_.size());
  if (without_detection != nullptr) without_detection->resize(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) {
    const Eigen::Isometry3d X_CO = X_CW * particles_[i].ToIsometry();
    if (without_detection == nullptr) {
      ll[i] = measurement_model_.LogLikelihood(prepared, X_CO);
    } else {
      const MeasurementModel::LikelihoodPair pair = measurement_model_.LogLikelihoodPair(prepared, X_CO);
      ll[i] = pair.with_detection;
      (*without_detection)[i] = pair.without_detection;
    }
  }
  return ll;
}

template <typename Likelihood>
std::vector<double> PoseFilter::EvaluateParticles(const char* caller, const Eigen::Isometry3d& X_WC,
                                                  Likelihood&& likelihood) const {
  NBV_DEMAND(initialized_, std::string(caller) + " on an uninitialised filter");
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<double> ll(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) {
    ll[i] = likelihood(X_CW * particles_[i].ToIsometry());
  }
  return ll;
}

std::vector<double> PoseFilter::ParticleLogLikelihoodsWithoutDetection(
    const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_WC) const {
  return EvaluateParticles("PoseFilter::ParticleLogLikelihoodsWithoutDetection", X_WC,
                           [&](const Eigen::Isometry3d& X_CO) {
                             return measurement_model_.LogLikelihoodWithoutDetection(prepared, X_CO);
                           });
}

std::vector<double> PoseFilter::ParticleCommonModeMarginalLogLikelihoods(
    const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_WC, double common_variance_m2,
    bool with_detection) const {
  return EvaluateParticles("PoseFilter::ParticleCommonModeMarginalLogLikelihoods", X_WC,
                           [&](const Eigen::Isometry3d& X_CO) {
                             return measurement_model_.CommonModeMarginalLogLikelihood(
                                 prepared, X_CO, common_variance_m2, with_detection);
                           });
}

int PoseFilter::MostProbableParticleInliers(const PreparedMeasurement& prepared,
                                            const Eigen::Isometry3d& X_WC,
                                            double common_variance_m2) const {
  NBV_DEMAND(initialized_, "PoseFilter::MostProbableParticleInliers on an uninitialised filter");
  const size_t top = std::max_element(weights_.begin(), weights_.end()) - weights_.begin();
  return measurement_model_.CountInliers(prepared, X_WC.inverse() * particles_[top].ToIsometry(),
                                         options_.inlier_chi2, common_variance_m2);
}

bool PoseFilter::LooksLost(const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_WC,
                           double common_variance_m2, int* top_inliers) const {
  const int num_matched = static_cast<int>(prepared.matched.size());
  if (num_matched < options_.min_hypothesis_inliers) return false;
  *top_inliers = MostProbableParticleInliers(prepared, X_WC, common_variance_m2);
  return *top_inliers < options_.lost_inlier_fraction * num_matched;
}

std::optional<Eigen::Isometry3d> PoseFilter::BetterHypothesis(const PreparedMeasurement& prepared,
                                                              const Eigen::Isometry3d& X_WC,
                                                              double common_variance_m2,
                                                              int top_inliers) {
  const auto hyp = internal::RansacAlign(measurement_model_, prepared, X_WC,
                                         options_.ransac_iterations, options_.inlier_chi2, rng_);
  if (!hyp || hyp->num_inliers < options_.min_hypothesis_inliers) return std::nullopt;
  const int hypothesis_inliers = measurement_model_.CountInliers(
      prepared, X_WC.inverse() * hyp->X_WO, options_.inlier_chi2, common_variance_m2);
  if (hypothesis_inliers < 2 * top_inliers) return std::nullopt;
  return hyp->X_WO;
}

bool PoseFilter::CheckLostAndReinitialize(const PreparedMeasurement& prepared,
                                          const Eigen::Isometry3d& X_WC,
                                          double common_variance_m2) {
  int top_inliers = 0;
  if (!LooksLost(prepared, X_WC, common_variance_m2, &top_inliers)) return false;
  const auto X_WO = BetterHypothesis(prepared, X_WC, common_variance_m2, top_inliers);
  if (!X_WO) return false;
  Initialize(Pose6::FromIsometry(*X_WO), options_.init_spread);
  ++num_reinitializations_;
  return true;
}

std::vector<int> PoseFilter::SystematicResample(const std::vector<double>& weights, int n,
                                                std::mt19937_64& rng) {
  NBV_DEMAND(!weights.empty() && n > 0, "SystematicResample needs weights and n > 0");
  std::uniform_real_distribution<double> u(0.0, 1.0 / n);
  double pointer = u(rng);
  double cumulative = weights[0];
  const int last = static_cast<int>(weights.size()) - 1;
  int j = 0;
  std::vector<int> index(n);
  for (int i = 0; i < n; ++i) {
    while (pointer > cumulative && j < last) cumulative += weights[++j];
    index[i] = j;
    pointer += 1.0 / n;
  }
  return index;
}

void PoseFilter::Resample() {
  moments_.reset();
  const int n = static_cast<int>(particles_.size());
  std::vector<Pose6> out(n);
  const std::vector<int> index = SystematicResample(weights_, n, rng_);
  for (int i = 0; i < n; ++i) out[i] = particles_[index[i]];
  Regularize(particles_, weights_, options_, &out, rng_);
  particles_ = std::move(out);
  weights_.assign(n, 1.0 / n);
}

double PoseFilter::EffectiveSampleSize() const { return nbv::EffectiveSampleSize(weights_); }

Pose6 PoseFilter::Mean() const {
  NBV_DEMAND(initialized_, "PoseFilter::Mean on an uninitialised filter");
  if (moments_) return moments_->mean;
  return PoseMean(particles_, weights_);
}

Matrix6d PoseFilter::Covariance() const { return MeanAndCovariance().covariance; }

PoseFilter::Moments PoseFilter::MeanAndCovariance() const {
  if (moments_) return *moments_;
  Moments m;
  m.mean = Mean();
  m.covariance = PoseResidualCovariance(particles_, weights_, m.mean);
  return m;
}

void PoseFilter::StoreMoments() {
  if (!initialized_) return;
  moments_.reset();
  moments_ = MeanAndCovariance();
}

void PoseFilter::SetParticles(std::vector<Pose6> particles, std::vector<double> weights) {
  if (particles.empty() || particles.size() != weights.size()) {
    throw std::invalid_argument("PoseFilter::SetParticles: " + std::to_string(particles.size()) +
                                " particles with " + std::to_string(weights.size()) +
                                " weights (need the same, non-zero number)");
  }
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("PoseFilter::SetParticles: negative or non-finite weight");
    sum += w;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("PoseFilter::SetParticles: weights sum to 0");
  for (double& w : weights) w /= sum;
  moments_.reset();
  particles_ = std::move(particles);
  weights_ = std::move(weights);
  initialized_ = true;
}

}  // namespace nbv
