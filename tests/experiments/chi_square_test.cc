#include "nbv/experiments/chi_square.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {

// Reference values from SciPy 1.10.1 (Debian 12 python3-scipy), computed independently:
//   /usr/bin/python3 -c "from scipy.stats import chi2; print(repr(chi2.ppf(p, k)))"
// and chi2.cdf(x, k) for the distribution function.
struct Quantile {
  double p, dof, x;
};
constexpr Quantile kScipyQuantiles[] = {
    {0.025, 6, 1.2373442457912027},   {0.975, 6, 14.44937533544792},
    {0.025, 600, 534.0185504659327},  {0.975, 600, 669.7691522164112},
    {0.025, 3000, 2850.084936519793}, {0.975, 3000, 3153.7034935989814},
    {0.5, 1, 0.454936423119572},      {0.001, 2, 0.002001000667167068},
    {0.999, 60000, 61076.190063230584}, {0.025, 60000, 59322.944846526},
};

TEST(ChiSquareQuantile, MatchesScipy) {
  for (const Quantile& q : kScipyQuantiles) {
    EXPECT_NEAR(ChiSquareQuantile(q.p, q.dof), q.x, 1e-10 * q.x) << "p " << q.p << " dof " << q.dof;
  }
}

TEST(ChiSquareCdf, MatchesScipy) {
  struct Cdf {
    double x, dof, p;
  };
  for (const Cdf& c : {Cdf{1.0, 6, 0.014387677966970684}, Cdf{12.5916, 6, 0.9500002330960038},
                       Cdf{600.0, 600, 0.5076777888862635}, Cdf{3.0, 1, 0.9167354833364496},
                       Cdf{0.01, 0.5, 0.2930808947210196}}) {
    EXPECT_NEAR(ChiSquareCdf(c.x, c.dof), c.p, 1e-12) << "x " << c.x << " dof " << c.dof;
  }
  EXPECT_EQ(ChiSquareCdf(0.0, 6), 0.0);
  EXPECT_EQ(ChiSquareCdf(-1.0, 6), 0.0);
}

TEST(RegularizedGammaP, ClosedFormsAtIntegerAndHalfOrders) {
  // P(1, x) = 1 - e^-x; P(2, x) = 1 - (1 + x) e^-x; P(1/2, x) = erf(sqrt(x)).
  for (double x : {0.1, 1.0, 2.5, 10.0, 40.0}) {
    EXPECT_NEAR(RegularizedGammaP(1.0, x), 1.0 - std::exp(-x), 1e-14) << x;
    EXPECT_NEAR(RegularizedGammaP(2.0, x), 1.0 - (1.0 + x) * std::exp(-x), 1e-14) << x;
    EXPECT_NEAR(RegularizedGammaP(0.5, x), std::erf(std::sqrt(x)), 1e-14) << x;
  }
}

TEST(ChiSquareQuantile, InvertsTheDistributionFunction) {
  for (double dof : {1.0, 6.0, 37.0, 1200.0}) {
    for (double p : {1e-6, 0.025, 0.3, 0.5, 0.975, 1 - 1e-6}) {
      EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, dof), dof), p, 1e-12) << p << " " << dof;
    }
  }
}

TEST(ChiSquareQuantile, RejectsBadArgumentsNamingThem) {
  for (double p : {0.0, 1.0, -0.5, 2.0}) {
    try {
      ChiSquareQuantile(p, 6);
      FAIL() << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("p = "), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ChiSquareQuantile(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(RegularizedGammaP(-1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RegularizedGammaP(1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::experiments
