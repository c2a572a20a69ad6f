#include "nbv/core/next_best_view_planner.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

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
  const auto record = [&](size_t m, double H_plus) {  // lines 7-8 for candidate m
    d.expected_entropy_bits[m] = H_plus;
    d.information_gain_bits[m] = d.current_entropy_bits - H_plus;  // line 8
    d.score[m] = d.information_gain_bits[m] - d.candidates[m].cost;
  };
  std::vector<size_t> evaluated;
  for (size_t m = 0; m < n; ++m) {
    if (evaluate[m]) {
      evaluated.push_back(m);
    } else {
      const double not_evaluated = std::numeric_limits<double>::quiet_NaN();
      d.expected_entropy_bits[m] = d.information_gain_bits[m] = d.score[m] = not_evaluated;
    }
  }
  if (fast) {
    // Each candidate has its own stream and FastExpectedEntropy is const, so the
    // candidates are scored in blocks, one per OpenCV thread (cv::setNumThreads),
    // with the same decision bit for bit (tested); within a block source by source
    // (EvaluateAll). The reference runs the descriptor matcher, which is not thread-safe:
    // it stays serial. The first exception is rethrown as it was.
    const int blocks =
        static_cast<int>(std::min<size_t>(std::max(1, cv::getNumThreads()), evaluated.size()));
    std::exception_ptr error;
    std::mutex error_mutex;
    cv::parallel_for_(cv::Range(0, blocks), [&](const cv::Range& range) {
      for (int b = range.start; b < range.end; ++b) {
        try {
          // Every blocks-th candidate: neighbours on the ring cost about the same, so the
          // blocks take about as long as each other.
          std::vector<size_t> mine;
          for (size_t k = b; k < evaluated.size(); k += blocks) mine.push_back(evaluated[k]);
          std::vector<const CandidateAction*> us;
          std::vector<std::mt19937_64> engines;
          for (const size_t m : mine) {
            us.push_back(&d.candidates[m]);
            engines.push_back(StreamFor(options_.seed, decision, m));
          }
          const std::vector<double> H_plus = fast->EvaluateAll(us, &engines);
          for (size_t k = 0; k < mine.size(); ++k) record(mine[k], H_plus[k]);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
    if (error) std::rethrow_exception(error);
  } else {
    for (const size_t m : evaluated) {  // lines 6-13
      std::mt19937_64 rng = StreamFor(options_.seed, decision, m);
      record(m, internal::ExpectedEntropyReference(state, d.candidates[m], options_, rng));
    }
  }
  d.chosen = SelectBestScore(d.score);  // lines 9-12
  return d;
}

}  // namespace nbv
