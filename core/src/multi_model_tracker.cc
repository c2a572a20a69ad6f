#include "nbv/core/multi_model_tracker.h"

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
  for (int i = 0; i < num_models(); ++i) {
    filters_[i].Predict(dt);                                            // F1 line 3, Eq. (11)
    log_likelihoods[i] = filters_[i].Update(measurement, matches[i], X_WC);  // lines 4-5
    last_num_matches_[i] = static_cast<int>(matches[i].size());
  }
  belief_.Update(log_likelihoods);  // F1 line 6, Eq. (7)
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

}  // namespace nbv
