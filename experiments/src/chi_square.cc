#include "nbv/experiments/chi_square.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace nbv::experiments {
namespace {

constexpr double kEpsilon = 1e-16;

// Both expansions need O(sqrt(a)) terms near x = a; this bound leaves a wide margin.
int MaxTerms(double a) { return 1000 + static_cast<int>(100.0 * std::sqrt(a)); }

// log(x^a e^-x / Gamma(a)), the common prefactor.
double LogPrefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

// P(a, x) by the series e^-x x^a / Gamma(a) * sum_n x^n / (a (a+1) ... (a+n)).
double SeriesP(double a, double x) {
  double term = 1.0 / a, sum = term;
  const int max_terms = MaxTerms(a);
  for (int n = 1; n < max_terms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) {
      return sum * std::exp(LogPrefactor(a, x));
    }
  }
  throw std::runtime_error("RegularizedGammaP: series did not converge for a = " +
                           std::to_string(a) + ", x = " + std::to_string(x));
}

// Q(a, x) by its continued fraction, evaluated with the modified Lentz method.
double ContinuedFractionQ(double a, double x) {
  constexpr double kTiny = std::numeric_limits<double>::min() / kEpsilon;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  const int max_terms = MaxTerms(a);
  for (int i = 1; i < max_terms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) return std::exp(LogPrefactor(a, x)) * h;
  }
  throw std::runtime_error("RegularizedGammaP: continued fraction did not converge for a = " +
                           std::to_string(a) + ", x = " + std::to_string(x));
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (!(a > 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument("RegularizedGammaP: a = " + std::to_string(a) + " must be > 0");
  }
  if (!(x >= 0.0) || !std::isfinite(x)) {
    throw std::invalid_argument("RegularizedGammaP: x = " + std::to_string(x) + " must be >= 0");
  }
  if (x == 0.0) return 0.0;
  return x < a + 1.0 ? SeriesP(a, x) : 1.0 - ContinuedFractionQ(a, x);
}

double ChiSquareCdf(double x, double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument("ChiSquareCdf: dof = " + std::to_string(dof) + " must be > 0");
  }
  if (std::isnan(x)) throw std::invalid_argument("ChiSquareCdf: x is NaN");
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return RegularizedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("ChiSquareQuantile: p = " + std::to_string(p) +
                                " must be in (0, 1)");
  }
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument("ChiSquareQuantile: dof = " + std::to_string(dof) +
                                " must be > 0");
  }
  // Bracket [lo, hi] with CDF(lo) <= p <= CDF(hi), then halve it until it cannot shrink.
  double lo = 0.0, hi = std::max(dof, 1.0);
  while (ChiSquareCdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 2000; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (ChiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace nbv::experiments
