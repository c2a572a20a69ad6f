#include "nbv/experiments/nees.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {

PoseCovariance Identity() { return PoseCovariance::Identity(); }

TEST(Nees, DiagonalCovarianceIsTheSumOfSquaredStandardisedErrors) {
  PoseVector e = PoseVector::Zero();
  e << 0.01, 0, 0, 0, 0, 0.02;
  PoseCovariance cov = Identity();
  cov(0, 0) = 1e-4;  // sd 1 cm: 1 sd off
  cov(5, 5) = 4e-4;  // sd 0.02 rad: 1 sd off
  EXPECT_NEAR(Nees(e, cov), 2.0, 1e-12);
}

TEST(Nees, CorrelatedCovarianceMatchesTheTwoByTwoInverse) {
  // x-y block [[a, c], [c, b]]: e^T S^-1 e = (b ex^2 - 2 c ex ey + a ey^2) / (a b - c^2)
  // = (4e-8 + 4e-8 + 4e-8) / 3e-8 = 4 by hand.
  const double a = 4e-4, b = 1e-4, c = 1e-4, ex = 0.02, ey = -0.01;
  PoseVector e = PoseVector::Zero();
  e[0] = ex;
  e[1] = ey;
  PoseCovariance cov = Identity();
  cov(0, 0) = a;
  cov(1, 1) = b;
  cov(0, 1) = cov(1, 0) = c;
  EXPECT_NEAR(Nees(e, cov), 4.0, 1e-10);
  // Ignoring the correlation would give ex^2/a + ey^2/b = 2.
}

TEST(Nees, CollapsedCovarianceIsFlooredNotHidden) {
  // Every particle one pose: Sigma = 0. A 1 mm error is then 1e-6 / 1e-12 = 1e6.
  PoseVector e = PoseVector::Zero();
  e[0] = 0.001;
  EXPECT_NEAR(Nees(e, PoseCovariance::Zero()), 1e6, 1e-4);
  // A rank-deficient covariance: full variance along y, none along x.
  PoseCovariance cov = PoseCovariance::Zero();
  cov(1, 1) = 1.0;
  e[1] = 2.0;
  EXPECT_NEAR(Nees(e, cov), 1e6 + 4.0, 1e-4);
}

TEST(Nees, NonFiniteInputIsAnError) {
  PoseVector e = PoseVector::Zero();
  PoseCovariance cov = Identity();
  cov(2, 2) = std::nan("");
  EXPECT_THROW(Nees(e, cov), std::invalid_argument);
  e[0] = INFINITY;
  EXPECT_THROW(Nees(e, Identity()), std::invalid_argument);
}

TEST(MeanNeesBand, MatchesScipy) {
  // /usr/bin/python3 -c "from scipy.stats import chi2; N = 100;
  //   print(repr(chi2.ppf(0.025, 6 * N) / N), repr(chi2.ppf(0.975, 6 * N) / N))"
  // (SciPy 1.10.1), for N = 1, 2 (12 dof), 100.
  struct Band {
    int frames;
    double low, high;
  };
  for (const Band& b : {Band{1, 1.2373442457912027, 14.44937533544792},
                        Band{2, 2.2018942534908508, 11.66833207932267},
                        Band{100, 5.340185504659327, 6.697691522164112}}) {
    const NeesBand band = MeanNeesBand(b.frames);
    EXPECT_NEAR(band.low, b.low, 1e-10 * b.low) << b.frames;
    EXPECT_NEAR(band.high, b.high, 1e-10 * b.high) << b.frames;
  }
  EXPECT_THROW(MeanNeesBand(0), std::invalid_argument);
  EXPECT_THROW(MeanNeesBand(5, 6, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::experiments
