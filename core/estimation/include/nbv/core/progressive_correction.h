#pragma once

#include <functional>
#include <vector>

namespace nbv {

/// Progressive correction of a particle filter's measurement update (Musso, Oudjane and
/// Le Gland, "Improving regularised particle filters", ch. 12 of Doucet, de Freitas and
/// Gordon (eds.), Sequential Monte Carlo Methods in Practice, 2001; the adaptive step is
/// that of adaptive tempering, e.g. Jasra et al. 2011). Eq. (12) weighs the predicted
/// particles with p(D_k | X)^kappa. When that likelihood is far narrower than the
/// predicted spread (an object the operator turns, ~200 points a frame), a handful of
/// particles carry all the weight: the posterior's covariance is then estimated from an
/// effective sample of 1-10, and such an estimate is far too small (its NEES is heavy
/// tailed). Progressive correction applies the exponent in steps phi_1 + ... + phi_S = kappa,
/// each as large as keeps the effective sample size at `ess_fraction` of what it was
/// before the step, and resamples and regularises (PoseFilter::Regularize) between
/// steps, so the particles move into the likelihood's support before the next, sharper
/// step. The target of every step is the same posterior p(X | D_1:k); only its sample
/// is better. These are the step's pieces, for one model (PoseFilter::Update) and for
/// the shared support of several (MultiModelTracker).

/// exp(log_prior[p] + phi * log_likelihood[p]) normalised to sum 1. Aborts when every
/// term is -inf or NaN, or the sizes differ.
std::vector<double> TemperedWeights(const std::vector<double>& log_prior,
                                    const std::vector<double>& log_likelihood, double phi);

/// 1 / sum w^2 of weights normalised to sum 1 (0 for an empty set).
double EffectiveSampleSize(const std::vector<double>& normalised_weights);

/// sum_i c[i] w_i of the normalised weight vectors w_i (one per model, same size);
/// c sums to 1.
std::vector<double> MixtureWeights(const std::vector<std::vector<double>>& weights,
                                   const std::vector<double>& c);

/// The next step: the largest phi in (0, remaining] for which the mixture (c) of the
/// models' TemperedWeights(log_prior[i], log_likelihood[i], phi) keeps an effective sample
/// size of at least ess_fraction times that at phi = 0; `remaining` itself when that
/// holds there. Found by bisection to remaining / 2^20 (the ESS falls with phi, as a
/// sharper likelihood concentrates the weights). One model: c = {1}.
double ProgressiveCorrectionStep(const std::vector<std::vector<double>>& log_prior,
                                 const std::vector<std::vector<double>>& log_likelihood,
                                 const std::vector<double>& c, double remaining,
                                 double ess_fraction);

/// The step loop of Eq. (12) in steps, for one model and for the shared support alike.
/// `log_prior` and `log_likelihood` (one vector per model) are this frame's, and the
/// weights already hold TemperedWeights(log_prior, log_likelihood, kappa) (one step). Each
/// step takes phi = ProgressiveCorrectionStep(..., remaining, ess_fraction) (the last,
/// `max_steps`, takes what remains) and calls set_weights(phi) to weigh the particles
/// with it, except a first step of all of kappa, whose weights are there already; until
/// nothing remains it then calls resample(), which must resample the particles and
/// refill both vectors for the resampled set. Returns the number of steps (1: Eq. (12) as
/// written).
int RunProgressiveCorrection(std::vector<std::vector<double>>* log_prior,
                             std::vector<std::vector<double>>* log_likelihood,
                             const std::vector<double>& c, double kappa, int max_steps,
                             double ess_fraction, const std::function<void(double phi)>& set_weights,
                             const std::function<void()>& resample);

}  // namespace nbv
