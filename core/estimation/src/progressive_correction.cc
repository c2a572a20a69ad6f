#include "nbv/core/progressive_correction.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nbv/core/check.h"

namespace nbv {

std::vector<double> TemperedWeights(const std::vector<double>& log_prior,
                                    const std::vector<double>& log_likelihood, double phi) {
  NBV_DEMAND(log_prior.size() == log_likelihood.size() && !log_prior.empty(),
             "TemperedWeights: needs as many likelihoods as prior weights, and at least one");
  const size_t n = log_prior.size();
  std::vector<double> w(n);
  double m = -std::numeric_limits<double>::infinity();
  for (size_t p = 0; p < n; ++p) {
    w[p] = log_prior[p] + phi * log_likelihood[p];
    if (std::isnan(w[p])) w[p] = -std::numeric_limits<double>::infinity();
    m = std::max(m, w[p]);
  }
  NBV_DEMAND(std::isfinite(m), "TemperedWeights: every particle's weight vanished");
  double sum = 0.0;
  for (double& v : w) {
    v = std::exp(v - m);
    sum += v;
  }
  for (double& v : w) v /= sum;
  return w;
}

double EffectiveSampleSize(const std::vector<double>& normalised_weights) {
  double s = 0.0;
  for (double w : normalised_weights) s += w * w;
  return s > 0.0 ? 1.0 / s : 0.0;
}

std::vector<double> MixtureWeights(const std::vector<std::vector<double>>& weights,
                                   const std::vector<double>& c) {
  NBV_DEMAND(!weights.empty() && weights.size() == c.size(),
             "MixtureWeights: needs one coefficient per weight vector");
  std::vector<double> q(weights[0].size(), 0.0);
  for (size_t i = 0; i < weights.size(); ++i) {
    NBV_DEMAND(weights[i].size() == q.size(), "MixtureWeights: weight vectors differ in size");
    for (size_t p = 0; p < q.size(); ++p) q[p] += c[i] * weights[i][p];
  }
  return q;
}

double ProgressiveCorrectionStep(const std::vector<std::vector<double>>& log_prior,
                                 const std::vector<std::vector<double>>& log_likelihood,
                                 const std::vector<double>& c, double remaining,
                                 double ess_fraction) {
  NBV_DEMAND(remaining > 0.0 && ess_fraction > 0.0 && ess_fraction <= 1.0,
             "ProgressiveCorrectionStep: needs remaining > 0 and ess_fraction in (0, 1]");
  NBV_DEMAND(log_prior.size() == log_likelihood.size(),
             "ProgressiveCorrectionStep: needs one likelihood vector per prior");
  auto ess = [&](double phi) {
    std::vector<std::vector<double>> w(log_prior.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = TemperedWeights(log_prior[i], log_likelihood[i], phi);
    return EffectiveSampleSize(MixtureWeights(w, c));
  };
  const double target = ess_fraction * ess(0.0);
  if (ess(remaining) >= target) return remaining;
  double lo = 0.0, hi = remaining;  // ess(lo) >= target > ess(hi)
  for (int k = 0; k < 20; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ess(mid) >= target ? lo : hi) = mid;
  }
  // At least one bisection interval: a step of 0 would never end.
  return std::max(lo, remaining / (1 << 20));
}

int RunProgressiveCorrection(std::vector<std::vector<double>>* log_prior,
                             std::vector<std::vector<double>>* log_likelihood,
                             const std::vector<double>& c, double kappa, int max_steps,
                             double ess_fraction, const std::function<void(double phi)>& set_weights,
                             const std::function<void()>& resample) {
  NBV_DEMAND(max_steps >= 1, "RunProgressiveCorrection: needs max_steps >= 1");
  double remaining = kappa;
  for (int step = 1;; ++step) {
    const double phi = step == max_steps ? remaining
                                         : ProgressiveCorrectionStep(*log_prior, *log_likelihood, c,
                                                                     remaining, ess_fraction);
    if (step > 1 || phi < kappa) set_weights(phi);  // else: the one-step weights stand
    remaining = phi < remaining ? remaining - phi : 0.0;
    if (remaining == 0.0) return step;
    resample();
  }
}

}  // namespace nbv
