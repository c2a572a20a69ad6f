#include "nbv/core/next_best_view_planner.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

#include "expected_entropy.h"
#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/internal/splitmix64.h"

namespace nbv {
namespace {

using internal::SplitMix64;

std::mt19937_64 StreamFor(std::uint64_t seed, std::uint64_t decision, std::uint64_t candidate) {
  return std::mt19937_64(SplitMix64(SplitMix64(SplitMix64(seed) ^ decision) ^ (candidate + 0x51ed27)));
}

}  // namespace

int SelectBestScore(const std::vector<double>& scores) {
  // Algorithm 1 lines 2-13: I_max = 0, u* = NULL; keep a candidate only if it beats I_max
  // (a NaN score, a candidate not evaluated, never does).
  double best = 0.0;
  int chosen = -1;
  for (size_t m = 0; m < scores.size(); ++m) {
    if (scores[m] > best) {
      best = scores[m];
      chosen = static_cast<int>(m);
    }
  }
  return chosen;
}

void NextBestViewPlannerOptions::Validate() const {
  ThrowUnlessInBounds(*this, "NextBestViewPlannerOptions.");
}

NextBestViewPlanner::NextBestViewPlanner(std::unique_ptr<ActionSpace> actions,
                                         const NextBestViewPlannerOptions& options)
    : actions_(std::move(actions)), options_(options) {
  options_.Validate();
  if (!actions_) throw std::invalid_argument("NextBestViewPlanner: action space is null");
}

std::vector<CandidateAction> NextBestViewPlanner::CalcPossibleControlActions(
    const Odometry& odometry) const {
  return actions_->Candidates(odometry);
}

double NextBestViewPlanner::CalcExpectedEntropy(const MultiModelTracker& state,
                                                const CandidateAction& u,
                                                std::mt19937_64& rng) const {
  if (options_.mode == NextBestViewPlannerOptions::Mode::kReference) {
    return internal::ExpectedEntropyReference(state, u, options_, rng);
  }
  internal::FastExpectedEntropy fast(state, options_, rng);
  return fast.Evaluate(u, rng);
}

Decision NextBestViewPlanner::DoDecide(const MultiModelTracker& state, const Odometry& odometry) {
  Decision d;
  d.planner = name();
  d.current_entropy_bits = state.entropy_bits();              // H_k (from F1)
  d.candidates = CalcPossibleControlActions(odometry);        // line 5
  const size_t n = d.candidates.size();
  d.expected_entropy_bits.resize(n);
  d.information_gain_bits.resize(n);
  d.score.resize(n);
  const std::uint64_t decision = static_cast<std::uint64_t>(num_decisions_++);
  const bool fast_mode = options_.mode == NextBestViewPlannerOptions::Mode::kFast;
  // A candidate with cost >= H_k scores at most H_k - cost <= 0 = I_max (E[H+] >= 0):
  // never u*. The fast path does not evaluate it (fast_skip_unwinnable).
  std::vector<bool> evaluate(n, true);
  if (fast_mode && options_.fast_skip_unwinnable) {
    for (size_t m = 0; m < n; ++m) {
      evaluate[m] = d.candidates[m].cost < d.current_entropy_bits;
    }
  }
  std::unique_ptr<internal::FastExpectedEntropy> fast;
  if (fast_mode && std::find(evaluate.begin(), evaluate.end(), true) != evaluate.end()) {
    std::mt19937_64 rng = StreamFor(options_.seed, decision, ~0ull);
    fast = std::make_unique<internal::FastExpectedEntropy>(state, options_, rng);
  }
  const auto score = [&](size_t m) {  // lines 6-13 for candidate m
    if (!evaluate[m]) {
      const double not_evaluated = std::numeric_limits<double>::quiet_NaN();
      d.expected_entropy_bits[m] = d.information_gain_bits[m] = d.score[m] = not_evaluated;
      return;
    }
    std::mt19937_64 rng = StreamFor(options_.seed, decision, m);
    const double H_plus = fast ? fast->Evaluate(d.candidates[m], rng)
                               : internal::ExpectedEntropyReference(state, d.candidates[m],
                                                                    options_, rng);
    d.expected_entropy_bits[m] = H_plus;
    d.information_gain_bits[m] = d.current_entropy_bits - H_plus;  // line 8
    d.score[m] = d.information_gain_bits[m] - d.candidates[m].cost;
  };
  if (fast) {
    // Each candidate has its own stream and FastExpectedEntropy::Evaluate is const, so the
    // candidates are scored concurrently on OpenCV's threads (cv::setNumThreads) with the
    // same decision bit for bit (tested). The reference runs the descriptor matcher, which
    // is not thread-safe: it stays serial. The first exception is rethrown as it was.
    std::exception_ptr error;
    std::mutex error_mutex;
    cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& range) {
      for (int m = range.start; m < range.end; ++m) {
        try {
          score(static_cast<size_t>(m));
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
    if (error) std::rethrow_exception(error);
  } else {
    for (size_t m = 0; m < n; ++m) score(m);
  }
  d.chosen = SelectBestScore(d.score);  // lines 9-12
  return d;
}

}  // namespace nbv
