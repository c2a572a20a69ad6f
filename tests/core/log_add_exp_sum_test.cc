#include "nbv/core/log_add_exp_sum.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace nbv {
namespace {

// The reference: log(e^a + e^b) term by term, in long double.
long double TermByTerm(long double a, long double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<long double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

// Terms spread as a likelihood's are (branches tens of nats apart or close, either side
// larger), and more of them than one fold of the product (512): the sum equals the
// term-by-term sum to rounding.
TEST(LogAddExpSum, EqualsTheTermByTermSum) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> level(-40.0, 30.0), gap(-60.0, 60.0);
  for (const int n : {1, 3, 511, 512, 513, 5000}) {
    LogAddExpSum sum;
    long double reference = 0.0L;
    for (int k = 0; k < n; ++k) {
      const double a = level(rng), b = a + gap(rng);
      sum.Add(a, b);
      reference += TermByTerm(a, b);
    }
    // Rounding of the running sums only (relative 1e-12): one factor left out or counted
    // twice moves the sum by up to log 2.
    EXPECT_NEAR(sum.value(), static_cast<double>(reference),
                1e-12 * (1.0 + std::abs(static_cast<double>(reference))))
        << n << " terms";
  }
}

// Equal branches add log 2 each: 5000 of them make the product 2^5000, far past
// DBL_MAX, unless it is folded into the log as it goes.
TEST(LogAddExpSum, DoesNotOverflowOnManyEqualBranches) {
  LogAddExpSum sum;
  for (int k = 0; k < 5000; ++k) sum.Add(1.0, 1.0);
  EXPECT_NEAR(sum.value(), 5000.0 * (1.0 + std::log(2.0)), 1e-9);
}

// A term without a second branch (b = -inf: no outlier model) adds a; constants add.
TEST(LogAddExpSum, MissingBranchAndConstants) {
  const double inf = std::numeric_limits<double>::infinity();
  LogAddExpSum sum;
  sum.Add(-3.0, -inf);
  sum.Add(-inf, 2.0);
  sum.AddConstant(0.25);
  EXPECT_EQ(sum.value(), -3.0 + 2.0 + 0.25);
  EXPECT_EQ(LogAddExpSum().value(), 0.0);
}

// AddWithShare returns the first branch's share e^a / (e^a + e^b), against the long double
// quotient, either side larger, near-equal and far apart; 1 or 0 with one branch -inf.
TEST(LogAddExpSum, AddWithShareReturnsTheFirstBranchsShare) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> level(-40.0, 30.0), gap(-60.0, 60.0);
  for (int k = 0; k < 2000; ++k) {
    const double a = level(rng), b = a + (k < 10 ? 1e-9 * k : gap(rng));
    LogAddExpSum sum;
    const long double expected = 1.0L / (1.0L + std::exp(static_cast<long double>(b) - a));
    EXPECT_NEAR(sum.AddWithShare(a, b), static_cast<double>(expected), 1e-15) << a << " " << b;
  }
  const double inf = std::numeric_limits<double>::infinity();
  LogAddExpSum sum;
  EXPECT_EQ(sum.AddWithShare(-3.0, -inf), 1.0);
  EXPECT_EQ(sum.AddWithShare(-inf, 2.0), 0.0);
}

}  // namespace
}  // namespace nbv
