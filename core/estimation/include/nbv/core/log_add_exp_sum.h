#pragma once

#include <cmath>
#include <limits>
#include <utility>

namespace nbv {

/// sum_k log(e^a_k + e^b_k), the sum of a measurement's mixture terms (Eq. 2's
/// log((1 - eps) N + eps c) of every match), with one exp per term and one log per sum:
///   log(e^a + e^b) = max(a, b) + log(1 + e^-|a - b|),
/// so the sum is sum_k max(a_k, b_k) + log prod_k (1 + e^-|a_k - b_k|). Term by term the
/// same value needs an exp and a log1p each (MeasurementModel::LogMatchTerm, the reference);
/// the two agree to rounding (tested). Every factor is in [1, 2], so the product is folded
/// into the log every kFold factors (2^kFold far below DBL_MAX) and never overflows.
/// A term whose b is -inf (no outlier branch) adds a; a and b must not both be -inf.
class LogAddExpSum {
 public:
  /// Adds log(e^a + e^b).
  void Add(double a, double b) { AddWithShare(a, b); }
  /// Add that also returns a's share e^a / (e^a + e^b) of the term (the mixture's
  /// responsibility of branch a), from the same exp.
  double AddWithShare(double a, double b) {
    const bool swapped = a < b;
    if (swapped) std::swap(a, b);
    max_sum_ += a;
    if (b == -std::numeric_limits<double>::infinity()) return swapped ? 0.0 : 1.0;
    const double e = std::exp(b - a);
    product_ *= 1.0 + e;
    if (++pending_ == kFold) {
      log_sum_ += std::log(product_);
      product_ = 1.0;
      pending_ = 0;
    }
    const double larger_share = 1.0 / (1.0 + e);
    return swapped ? e * larger_share : larger_share;
  }
  /// Adds a constant term.
  void AddConstant(double c) { max_sum_ += c; }
  /// The sum so far.
  double value() const { return max_sum_ + (log_sum_ + std::log(product_)); }

 private:
  static constexpr int kFold = 512;
  double max_sum_ = 0.0;
  double log_sum_ = 0.0;
  double product_ = 1.0;
  int pending_ = 0;
};

}  // namespace nbv
