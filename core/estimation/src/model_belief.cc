#include "nbv/core/model_belief.h"

#include "nbv/core/internal/prior_checks.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/core/check.h"

namespace nbv {

double LogSumExp(const std::vector<double>& v) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : v) m = std::max(m, x);
  if (m == -std::numeric_limits<double>::infinity()) return m;
  double s = 0.0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

ModelBelief::ModelBelief(const std::vector<double>& priors, double floor) : floor_(floor) {
  if (priors.empty()) throw std::invalid_argument("ModelBelief: no models (empty prior list)");
  double sum = 0.0;
  for (size_t i = 0; i < priors.size(); ++i) {
    internal::CheckPrior("ModelBelief: model " + std::to_string(i), priors[i]);
    sum += priors[i];
  }
  internal::CheckPriorSum("ModelBelief", sum);
  if (!(floor >= 0.0 && floor * static_cast<double>(priors.size()) < 1.0)) {
    std::ostringstream os;
    os << "ModelBelief: floor = " << floor << ", must be in [0, 1/" << priors.size() << ")";
    throw std::invalid_argument(os.str());
  }
  log_p_.resize(priors.size());
  for (size_t i = 0; i < priors.size(); ++i) log_p_[i] = std::log(priors[i] / sum);  // Eq. (15)
}

std::vector<double> ModelBelief::PosteriorLog(const std::vector<double>& log_likelihoods) const {
  if (log_likelihoods.size() != log_p_.size()) {
    throw std::invalid_argument("ModelBelief::Update: " + std::to_string(log_likelihoods.size()) +
                                " likelihoods for " + std::to_string(log_p_.size()) + " models");
  }
  std::vector<double> post(log_p_.size());
  bool any_finite = false;
  for (size_t i = 0; i < log_p_.size(); ++i) {
    const double l = log_likelihoods[i];
    if (std::isnan(l) || l == std::numeric_limits<double>::infinity()) {
      std::ostringstream os;
      os << "ModelBelief::Update: log-likelihood of model " << i << " = " << l
         << ", must be finite or -inf";
      throw std::invalid_argument(os.str());
    }
    if (std::isfinite(l) && std::isfinite(log_p_[i])) any_finite = true;
    post[i] = log_p_[i] + l;  // numerator of Eq. (7)
  }
  if (!any_finite) return log_p_;  // no model explains anything: no information
  const double norm = LogSumExp(post);  // log of the denominator of Eq. (7) (eta_1)
  for (double& x : post) x -= norm;
  return post;
}

void ModelBelief::Update(const std::vector<double>& log_likelihoods) {
  std::vector<double> post = PosteriorLog(log_likelihoods);
  if (floor_ > 0.0) {
    // Raise every probability to the floor, then renormalise (a ruled-out model can return).
    const double log_floor = std::log(floor_);
    for (double& x : post) x = std::max(x, log_floor);
    const double norm = LogSumExp(post);
    for (double& x : post) x -= norm;
  }
  log_p_ = std::move(post);
}

std::vector<double> ModelBelief::Probabilities() const {
  std::vector<double> p(log_p_.size());
  for (size_t i = 0; i < p.size(); ++i) p[i] = std::exp(log_p_[i]);
  return p;
}

double ModelBelief::probability(int i) const {
  NBV_DEMAND(i >= 0 && i < num_models(), "ModelBelief::probability: index out of range");
  return std::exp(log_p_[i]);
}

int ModelBelief::MostLikely() const {
  return static_cast<int>(std::max_element(log_p_.begin(), log_p_.end()) - log_p_.begin());
}

double ModelBelief::EntropyBits() const { return EntropyBitsFromLog(log_p_); }

double ModelBelief::EntropyBits(const std::vector<double>& p) {
  double h = 0.0;
  for (double x : p) {
    if (x > 0.0) h -= x * std::log2(x);
  }
  return h;
}

double ModelBelief::EntropyBitsFromLog(const std::vector<double>& log_weights) {
  // With m = max l, w = exp(l - m), Z = sum w:  H = log Z - sum w (l - m) / Z  (nats).
  double m = -std::numeric_limits<double>::infinity();
  for (double l : log_weights) m = std::max(m, l);
  NBV_DEMAND(std::isfinite(m), "EntropyBitsFromLog: no finite weight");
  double z = 0.0, s = 0.0;
  for (double l : log_weights) {
    if (!std::isfinite(l)) continue;
    const double d = l - m;
    const double w = std::exp(d);
    z += w;
    s += w * d;
  }
  return std::max(0.0, (std::log(z) - s / z) / std::log(2.0));
}

}  // namespace nbv
