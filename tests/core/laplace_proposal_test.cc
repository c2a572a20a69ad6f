// Laplace's approximation of a pose posterior and the Gaussian proposal drawn from it
// (laplace_proposal.h), against closed forms.
#include "nbv/core/laplace_proposal.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "compare_matrices.h"

namespace nbv {
namespace {

// A Gaussian log-likelihood in the tangent coordinates about `centre`: -1/2 d^T A d,
// d = PoseMinus(X, centre).
PoseLogLikelihoods GaussianLogLikelihood(const Pose6& centre, const Matrix6d& A) {
  return [centre, A](const std::vector<Pose6>& poses) {
    std::vector<double> out;
    for (const Pose6& X : poses) {
      const Vector6d d = PoseMinus(X, centre);
      out.push_back(-0.5 * d.dot(A * d));
    }
    return out;
  };
}

Matrix6d SomeInformation() {
  // mm and mrad scales, correlated: B^T B with B fixed.
  Matrix6d B;
  B << 900, 10, 0, 3, 0, 40,   //
      0, 700, 20, 0, 5, 0,     //
      30, 0, 1200, 0, 0, 8,    //
      0, 4, 0, 300, 20, 0,     //
      2, 0, 0, 10, 250, 5,     //
      0, 60, 3, 0, 0, 150;
  return B.transpose() * B;
}

TEST(LaplacePosterior, IsTheGaussianPosteriorForAGaussianLikelihood) {
  const Pose6 prior_mean{0.1, -0.2, 0.05, 0.01, -0.02, 1.2};
  const Vector6d prior_sigma = (Vector6d() << 0.03, 0.03, 0.01, 0.03, 0.03, 0.08).finished();
  const Matrix6d A = SomeInformation();
  const double kappa = 0.3;
  const Vector6d step = 0.01 * prior_sigma;
  // Independently: precision P = diag(1/s^2) + kappa A, mean P^-1 kappa A c, c the
  // likelihood's centre's offset from the prior mean.
  const Matrix6d P = Matrix6d(prior_sigma.cwiseAbs2().cwiseInverse().asDiagonal()) + kappa * A;
  const Matrix6d covariance = P.inverse();
  // Centred on the prior's mean: PoseMinus(PosePlus(m, tau), m) = tau, so the curvature is A.
  const auto centred = LaplacePosterior(prior_mean, prior_mean, prior_sigma, kappa, step,
                                        GaussianLogLikelihood(prior_mean, A));
  ASSERT_TRUE(centred.has_value());
  EXPECT_TRUE(test::CompareMatrices(centred->covariance, covariance, 1e-5 * covariance.norm()));
  EXPECT_TRUE(test::CompareMatrices(PoseMinus(centred->mean, prior_mean), Vector6d::Zero(), 1e-12));
  // The likelihood's centre off the prior's mean in translation (which composes as vectors):
  // the Newton step lands on the posterior mean.
  const Vector6d c = (Vector6d() << 4e-3, -3e-3, 2e-3, 0, 0, 0).finished();
  const auto off = LaplacePosterior(prior_mean, prior_mean, prior_sigma, kappa, step,
                                    GaussianLogLikelihood(PosePlus(prior_mean, c), A));
  ASSERT_TRUE(off.has_value());
  EXPECT_TRUE(test::CompareMatrices(off->covariance, covariance, 1e-5 * covariance.norm()));
  const Vector6d mean = covariance * (kappa * A * c);
  EXPECT_TRUE(test::CompareMatrices(PoseMinus(off->mean, prior_mean), mean, 1e-8));
  // Taken about a pose off the mode (`at` not the prior's mean) it reaches the same mean.
  const Pose6 at = PosePlus(prior_mean, (Vector6d() << 1e-3, 1e-3, -1e-3, 0, 0, 0).finished());
  const auto from_at = LaplacePosterior(at, prior_mean, prior_sigma, kappa, step,
                                        GaussianLogLikelihood(PosePlus(prior_mean, c), A));
  ASSERT_TRUE(from_at.has_value());
  EXPECT_TRUE(test::CompareMatrices(PoseMinus(from_at->mean, prior_mean), mean, 1e-8));
}

TEST(LaplacePosterior, IsEmptyAwayFromAMaximum) {
  const Pose6 at{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Vector6d sigma = Vector6d::Constant(0.03);
  // A likelihood with a minimum at `at` much sharper than the prior: not positive definite.
  const auto minimum = LaplacePosterior(at, at, sigma, 1.0, 0.01 * sigma,
                                        GaussianLogLikelihood(at, -SomeInformation()));
  EXPECT_FALSE(minimum.has_value());
  const auto not_finite = LaplacePosterior(at, at, sigma, 1.0, 0.01 * sigma, [](const std::vector<Pose6>& p) {
    std::vector<double> v(p.size(), 0.0);
    v[3] = NAN;
    return v;
  });
  EXPECT_FALSE(not_finite.has_value());
}

TEST(DrawGaussianProposal, WeighsTheDrawsAsPriorOverProposal) {
  const Pose6 prior_mean{0.1, -0.2, 0.05, 0.01, -0.02, 1.2};
  const Vector6d prior_sigma = (Vector6d() << 0.03, 0.03, 0.01, 0.03, 0.03, 0.08).finished();
  LaplaceApproximation q;
  q.mean = PosePlus(prior_mean, Vector6d::Constant(1e-3));
  q.covariance = SomeInformation().inverse();
  std::mt19937_64 rng(7);
  const ProposalDraws draws = DrawGaussianProposal(q, prior_mean, prior_sigma, 50, rng);
  ASSERT_EQ(draws.poses.size(), 50u);
  ASSERT_EQ(draws.log_prior_over_proposal.size(), 50u);
  // log N(X; prior) - log q(X), each from its own density (q's with the full inverse, not its
  // Cholesky factor), differences between draws (the constants cancel).
  const Matrix6d q_information = q.covariance.inverse();
  auto independent = [&](const Pose6& X) {
    const Vector6d a = PoseMinus(X, prior_mean).cwiseQuotient(prior_sigma);
    const Vector6d b = PoseMinus(X, q.mean);
    return -0.5 * a.squaredNorm() + 0.5 * b.dot(q_information * b);
  };
  Vector6d sum = Vector6d::Zero();  // of the draws' offsets from q's mean
  for (size_t p = 0; p < draws.poses.size(); ++p) {
    EXPECT_NEAR(draws.log_prior_over_proposal[p] - draws.log_prior_over_proposal[0],
                independent(draws.poses[p]) - independent(draws.poses[0]), 1e-6);
    sum += PoseMinus(draws.poses[p], q.mean);
  }
  // The draws are from q: their mean offset, against q's covariance / 50, is a chi-square(6)
  // value, below 22.5 with probability 0.999.
  const Vector6d mean_offset = sum / 50.0;
  EXPECT_LT(mean_offset.dot(50.0 * q_information * mean_offset), 22.5);
}

}  // namespace
}  // namespace nbv
