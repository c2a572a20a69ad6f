#pragma once

#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "nbv/core/pose_algebra.h"

namespace nbv {

/// The pose update's log-likelihood at many poses at once (one value a pose).
using PoseLogLikelihoods = std::function<std::vector<double>(const std::vector<Pose6>&)>;

/// Laplace's approximation to the posterior N(prior_mean, diag(prior_sigma^2)) p(D | X)^kappa
/// about `at` (a pose near its maximum: the hypothesis of a RANSAC fit), in PosePlus's
/// tangent coordinates: with g and H the gradient and Hessian of kappa log p(D | PosePlus(at,
/// tau)) at tau = 0 (central differences with steps `step`, 6 values > 0, from 1 + 2 * 6 +
/// 4 * 15 = 73 poses evaluated in one call) and the prior's own at `at`,
///   information = diag(1 / prior_sigma^2) - H,  mean = PosePlus(at, information^-1 g_total),
/// one Newton step. Empty when the information is not positive definite (`at` is not near a
/// maximum, or the likelihood is not smooth there: a view-bin edge of the detection terms
/// between the steps) or a value is not finite.
struct LaplaceApproximation {
  Pose6 mean;
  Matrix6d covariance = Matrix6d::Identity();
};
std::optional<LaplaceApproximation> LaplacePosterior(const Pose6& at, const Pose6& prior_mean,
                                                     const Vector6d& prior_sigma, double kappa,
                                                     const Vector6d& step,
                                                     const PoseLogLikelihoods& log_likelihood);

/// n draws X_p = PosePlus(mean, L z_p), z_p ~ N(0, 1), L L^T = covariance (the proposal
/// q), each with log(N(X_p; prior_mean, diag(prior_sigma^2)) / q(X_p)) up to a constant
/// common to all: the log weight that makes the draws a weighted sample of that Gaussian
/// prior in PosePlus's tangent coordinates (the tangent maps' Jacobians taken as 1, as the
/// filter's PosePlus noise takes them everywhere).
struct ProposalDraws {
  std::vector<Pose6> poses;
  std::vector<double> log_prior_over_proposal;
};
ProposalDraws DrawGaussianProposal(const LaplaceApproximation& proposal, const Pose6& prior_mean,
                                   const Vector6d& prior_sigma, int n, std::mt19937_64& rng);

}  // namespace nbv
