#include "nbv/core/laplace_proposal.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "nbv/core/check.h"

namespace nbv {

std::optional<LaplaceApproximation> LaplacePosterior(const Pose6& at, const Pose6& prior_mean,
                                                     const Vector6d& prior_sigma, double kappa,
                                                     const Vector6d& step,
                                                     const PoseLogLikelihoods& log_likelihood) {
  NBV_DEMAND((step.array() > 0.0).all() && (prior_sigma.array() > 0.0).all() && kappa >= 0.0,
             "LaplacePosterior: steps and prior sigmas must be > 0, kappa >= 0");
  // The stencil: `at`, +-h_a e_a, and (+-h_a e_a +- h_b e_b) for a < b.
  std::vector<Pose6> poses{at};
  auto push = [&](int a, double sa, int b, double sb) {
    Vector6d tau = Vector6d::Zero();
    tau[a] += sa * step[a];
    if (b >= 0) tau[b] += sb * step[b];
    poses.push_back(PosePlus(at, tau));
  };
  for (int a = 0; a < 6; ++a) {
    push(a, 1, -1, 0);
    push(a, -1, -1, 0);
  }
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      push(a, 1, b, 1);
      push(a, 1, b, -1);
      push(a, -1, b, 1);
      push(a, -1, b, -1);
    }
  }
  const std::vector<double> f = log_likelihood(poses);
  NBV_DEMAND(f.size() == poses.size(), "LaplacePosterior: one value a pose");
  for (double v : f) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  Vector6d gradient;
  Matrix6d hessian;
  for (int a = 0; a < 6; ++a) {
    gradient[a] = kappa * (f[1 + 2 * a] - f[2 + 2 * a]) / (2.0 * step[a]);
    hessian(a, a) = kappa * (f[1 + 2 * a] - 2.0 * f[0] + f[2 + 2 * a]) / (step[a] * step[a]);
  }
  int k = 13;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b, k += 4) {
      hessian(a, b) = hessian(b, a) =
          kappa * (f[k] - f[k + 1] - f[k + 2] + f[k + 3]) / (4.0 * step[a] * step[b]);
    }
  }
  // The prior's gradient at `at`: -(tau_at / sigma^2), tau_at = at - prior_mean.
  const Vector6d prior_precision = prior_sigma.cwiseAbs2().cwiseInverse();
  gradient -= prior_precision.cwiseProduct(PoseMinus(at, prior_mean));
  const Matrix6d information = Matrix6d(prior_precision.asDiagonal()) - hessian;
  const Eigen::LLT<Matrix6d> llt(information);
  if (llt.info() != Eigen::Success) return std::nullopt;
  LaplaceApproximation out;
  out.covariance = llt.solve(Matrix6d::Identity());
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  const Vector6d newton = out.covariance * gradient;
  if (!out.covariance.allFinite() || !newton.allFinite()) return std::nullopt;
  out.mean = PosePlus(at, newton);
  return out;
}

ProposalDraws DrawGaussianProposal(const LaplaceApproximation& proposal, const Pose6& prior_mean,
                                   const Vector6d& prior_sigma, int n, std::mt19937_64& rng) {
  const Eigen::LLT<Matrix6d> llt(proposal.covariance);
  NBV_DEMAND(llt.info() == Eigen::Success && n > 0 && (prior_sigma.array() > 0.0).all(),
             "DrawGaussianProposal: the covariance must be positive definite, n > 0, the prior "
             "sigmas > 0");
  const Matrix6d L = llt.matrixL();
  std::normal_distribution<double> normal(0.0, 1.0);
  ProposalDraws out;
  out.poses.reserve(n);
  out.log_prior_over_proposal.reserve(n);
  for (int p = 0; p < n; ++p) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z[k] = normal(rng);
    const Pose6 X = PosePlus(proposal.mean, Vector6d(L * z));
    out.poses.push_back(X);
    out.log_prior_over_proposal.push_back(
        -0.5 * PoseMinus(X, prior_mean).cwiseQuotient(prior_sigma).squaredNorm() +
        0.5 * z.squaredNorm());
  }
  return out;
}

}  // namespace nbv
