#include "nbv/core/multi_model_tracker.h"

#include "nbv/core/check.h"

#include <limits>

#include <algorithm>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nbv {

void MultiModelTrackerOptions::Validate() const {
  filter.Validate();
  measurement.Validate();
  matcher.Validate();
  if (!(probability_floor >= 0.0 && probability_floor < 1.0)) {
    std::ostringstream os;
    os << "MultiModelTrackerOptions.probability_floor = " << probability_floor
       << ": must be in [0, 1 / num_models)";
    throw std::invalid_argument(os.str());
  }
}

namespace {
const ModelDatabase& Validated(const ModelDatabase& db, const MultiModelTrackerOptions& o) {
  db.Validate();
  o.Validate();
  return db;
}
}  // namespace

MultiModelTracker::MultiModelTracker(const ModelDatabase& database,
                                     const MultiModelTrackerOptions& options)
    : database_(&Validated(database, options)),
      options_(options),
      matcher_(database, options.matcher),
      belief_(database.priors(), options.probability_floor) {
  for (int i = 0; i < database.num_models(); ++i) {
    const std::uint64_t seed =
        options_.common_random_numbers ? options_.seed : options_.seed + static_cast<std::uint64_t>(i);
    filters_.emplace_back(database.model(i), options_.filter, options_.measurement, seed);
  }
  last_log_likelihoods_.assign(database.num_models(), 0.0);
  last_num_matches_.assign(database.num_models(), 0);
  shared_rng_.seed(options_.seed ^ 0x5eedc0ffee123457ull);
  if (options_.identity_matching) matcher_.UseIdentities(MatchFeatureIdentities(database, matcher_));
}

double MultiModelTracker::Update(const Measurement& measurement, const Eigen::Isometry3d& X_WC) {
  return Update(measurement, matcher_.Match(measurement), X_WC);
}

double MultiModelTracker::Update(const Measurement& measurement,
                                 const std::vector<std::vector<FeatureMatch>>& matches,
                                 const Eigen::Isometry3d& X_WC) {
  if (static_cast<int>(matches.size()) != num_models()) {
    throw std::invalid_argument("MultiModelTracker::Update: " + std::to_string(matches.size()) +
                                " match lists for " + std::to_string(num_models()) + " models");
  }
  if (!std::isfinite(measurement.stamp_s)) {
    throw std::invalid_argument("MultiModelTracker::Update: measurement stamp is not finite");
  }
  if (last_stamp_s_ >= 0.0 && measurement.stamp_s < last_stamp_s_) {
    std::ostringstream os;
    os << "MultiModelTracker::Update: measurement stamp " << measurement.stamp_s
       << " s is before the previous one (" << last_stamp_s_ << " s)";
    throw std::invalid_argument(os.str());
  }
  const double dt = last_stamp_s_ >= 0.0 ? measurement.stamp_s - last_stamp_s_ : 0.0;
  std::vector<double> log_likelihoods(num_models());
  if (options_.shared_support) {
    log_likelihoods = SharedUpdate(measurement, matches, X_WC, dt);  // F1 lines 3-5
  } else {
    for (int i = 0; i < num_models(); ++i) {
      filters_[i].Predict(dt);                                            // F1 line 3, Eq. (11)
      log_likelihoods[i] = filters_[i].Update(measurement, matches[i], X_WC);  // lines 4-5
    }
  }
  for (int i = 0; i < num_models(); ++i) {
    last_num_matches_[i] = static_cast<int>(matches[i].size());
  }
  belief_.Update(log_likelihoods);  // F1 line 6, Eq. (7)
  if (options_.shared_support && shared_initialized_) SharedResample();
  last_log_likelihoods_ = log_likelihoods;
  last_stamp_s_ = measurement.stamp_s;
  ++num_updates_;
  return belief_.EntropyBits();  // F1 line 7, Eq. (4)
}

const PoseFilter& MultiModelTracker::filter(int model) const {
  if (model < 0 || model >= num_models()) {
    throw std::invalid_argument("MultiModelTracker: model index " + std::to_string(model) +
                                " out of range");
  }
  return filters_[model];
}

PoseFilter& MultiModelTracker::mutable_filter(int model) {
  return const_cast<PoseFilter&>(static_cast<const MultiModelTracker*>(this)->filter(model));
}

ModelEstimate MultiModelTracker::Estimate(int model) const {
  const PoseFilter& f = filter(model);
  ModelEstimate e;
  e.initialized = f.initialized();
  if (e.initialized) {
    e.mean_X_WO = f.Mean();
    e.covariance = f.Covariance();
  }
  e.probability = belief_.probability(model);
  e.log_likelihood = last_log_likelihoods_[model];
  e.num_matches = last_num_matches_[model];
  return e;
}

namespace {

// log sum_p exp(log_w[p]) and the normalised weights exp(log_w[p]) / sum.
double NormaliseLogWeights(const std::vector<double>& log_w, std::vector<double>* weights) {
  double m = -std::numeric_limits<double>::infinity();
  for (double v : log_w) m = std::max(m, v);
  NBV_DEMAND(std::isfinite(m), "MultiModelTracker: all particle likelihoods vanished");
  double sum = 0.0;
  for (double v : log_w) sum += std::exp(v - m);
  weights->resize(log_w.size());
  for (size_t p = 0; p < log_w.size(); ++p) (*weights)[p] = std::exp(log_w[p] - m) / sum;
  return m + std::log(sum);
}

}  // namespace

std::vector<double> MultiModelTracker::SharedUpdate(
    const Measurement& measurement, const std::vector<std::vector<FeatureMatch>>& matches,
    const Eigen::Isometry3d& X_WC, double dt_s) {
  const int n_models = num_models();
  std::vector<PreparedMeasurement> prepared;
  prepared.reserve(n_models);
  for (int i = 0; i < n_models; ++i) {
    prepared.push_back(filters_[i].measurement_model().Prepare(measurement, matches[i]));
  }
  std::vector<double> log_l(n_models);
  if (!shared_initialized_) {
    if (!SharedInitialize(measurement, matches, X_WC, /*only_if_lost=*/false)) {
      // No pose hypothesis yet: under every model every feature is clutter (Eq. 10 with
      // nothing to integrate over).
      for (int i = 0; i < n_models; ++i) {
        log_l[i] = filters_[i].measurement_model().ClutterOnlyLogLikelihood(prepared[i]);
      }
      return log_l;
    }
  } else {
    // Eq. (11), once for all models: the same random walk moves the common support; each
    // model keeps its own weights, so bel_k,i = sum_p w_i,p delta(X - X_p).
    std::vector<Pose6> support = filters_[0].particles();
    for (Pose6& x : support) x = PoseFilter::RandomWalk(x, dt_s, options_.filter, shared_rng_);
    for (int i = 0; i < n_models; ++i) filters_[i].SetParticles(support, filters_[i].weights());
  }
  // Eq. (12) and Eq. (10): p(D_k | M_i) = sum_p w_i,p p(D_k | X_p, M_i).
  auto weigh = [&](bool uniform_prior) {
    for (int i = 0; i < n_models; ++i) {
      std::vector<double> log_w = filters_[i].ParticleLogLikelihoods(prepared[i], X_WC);
      const std::vector<double>& w = filters_[i].weights();
      const double log_n = std::log(static_cast<double>(log_w.size()));
      for (size_t p = 0; p < log_w.size(); ++p) {
        log_w[p] += uniform_prior ? -log_n : std::log(w[p]);
      }
      std::vector<double> posterior;
      log_l[i] = NormaliseLogWeights(log_w, &posterior);
      filters_[i].SetParticles(filters_[i].particles(), std::move(posterior));
    }
  };
  weigh(false);
  if (options_.filter.reinitialize_when_lost &&
      SharedInitialize(measurement, matches, X_WC, /*only_if_lost=*/true)) {
    ++num_shared_reinitializations_;
    weigh(true);  // this frame's evidence under the new support
  }
  return log_l;
}

bool MultiModelTracker::SharedInitialize(const Measurement& measurement,
                                         const std::vector<std::vector<FeatureMatch>>& matches,
                                         const Eigen::Isometry3d& X_WC, bool only_if_lost) {
  // The hypothesis comes from the model with the most matches (the first on ties).
  int best = 0;
  for (int i = 1; i < num_models(); ++i) {
    if (matches[i].size() > matches[best].size()) best = i;
  }
  const PoseFilterOptions& fo = options_.filter;
  const int num_matched = static_cast<int>(matches[best].size());
  if (num_matched < fo.min_hypothesis_inliers) return false;
  const MeasurementModel& model = filters_[best].measurement_model();
  const PreparedMeasurement prepared = model.Prepare(measurement, matches[best]);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  int mean_inliers = 0;
  if (only_if_lost) {
    mean_inliers = model.CountInliers(prepared, X_CW * filters_[best].Mean().ToIsometry(),
                                      fo.inlier_chi2);
    if (mean_inliers >= fo.lost_inlier_fraction * num_matched) return false;
  }
  PoseFilter probe = filters_[best];  // RANSAC on a copy: the filters stay as they are
  if (!probe.InitializeFromMeasurement(measurement, matches[best], X_WC)) return false;
  if (only_if_lost) {
    const int hypothesis_inliers =
        model.CountInliers(prepared, X_CW * probe.particles()[0].ToIsometry(), fo.inlier_chi2);
    if (hypothesis_inliers < 2 * mean_inliers) return false;
  }
  const std::vector<double> uniform(probe.particles().size(), 1.0);
  for (int i = 0; i < num_models(); ++i) filters_[i].SetParticles(probe.particles(), uniform);
  shared_initialized_ = true;
  return true;
}

void MultiModelTracker::SharedResample() {
  // The defensive mixture q = 1/2 sum_i P_i bel_i + 1/2 mean_i bel_i: the common support
  // follows the probable models but keeps particles where every model's belief lives.
  const int n_models = num_models();
  const std::vector<double> probability = belief_.Probabilities();
  const size_t n = filters_[0].particles().size();
  std::vector<double> q(n, 0.0);
  for (int i = 0; i < n_models; ++i) {
    const std::vector<double>& w = filters_[i].weights();
    const double c = 0.5 * probability[i] + 0.5 / n_models;
    for (size_t p = 0; p < n; ++p) q[p] += c * w[p];
  }
  double sum_sq = 0.0;
  for (double v : q) sum_sq += v * v;
  if (1.0 / sum_sq >= options_.filter.resample_ess_fraction * static_cast<double>(n)) return;
  // Systematic resampling from q; each model's weights become bel_i / q at the draws.
  const std::vector<int> index = PoseFilter::SystematicResample(q, static_cast<int>(n), shared_rng_);
  std::vector<Pose6> support(n);
  for (size_t k = 0; k < n; ++k) support[k] = filters_[0].particles()[index[k]];
  for (int i = 0; i < n_models; ++i) {
    const std::vector<double>& w = filters_[i].weights();
    std::vector<double> resampled(n);
    double total = 0.0;
    for (size_t k = 0; k < n; ++k) {
      resampled[k] = w[index[k]] / q[index[k]];
      total += resampled[k];
    }
    if (!(total > 0.0)) resampled.assign(n, 1.0);
    filters_[i].SetParticles(support, std::move(resampled));
  }
}

}  // namespace nbv
