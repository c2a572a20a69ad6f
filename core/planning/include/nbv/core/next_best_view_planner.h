#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "nbv/core/action_planner.h"
#include "nbv/core/action_space.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/name_value.h"
#include "nbv/core/odometry.h"

namespace nbv {

struct NextBestViewPlannerOptions {
  enum class Mode {
    /// F2 exactly as written: every simulated measurement D~ is built as a Measurement
    /// with descriptors, matched to every model with the ModelMatcher, and scored against
    /// every particle of every model's predicted belief.
    kReference,
    /// The fast path (expected_entropy_fast.cc documents each approximation).
    kFast,
  };
  Mode mode = Mode::kFast;
  int num_samples = 100;   ///< N, Monte Carlo samples per model (Eq. 19), > 0
  std::uint64_t seed = 1;  ///< every decision's draws derive from it
  /// Predicted belief bel_k+1,i: the random walk over max(duration, this) seconds, >= 0.
  double min_prediction_horizon_s = 0.0;

  // Fast path.
  /// Source poses per model: the simulated measurements of model i are drawn at this many
  /// particles of bel_k+1,i (systematic resampling), > 0. At num_samples every sample has
  /// its own pose, as in the reference; fewer is cheaper but noisier wherever visibility
  /// depends on the pose uncertainty (sample n uses pose n mod fast_pose_samples).
  int fast_pose_samples = 100;
  /// Feature identities whose log-likelihood contribution differs by less than this
  /// (nats) across all models carry no information and are skipped, >= 0.
  double fast_uninformative_tolerance_nats = 1e-6;
  /// Models with p_k,i below this are not simulated as the source of D~ (their share of
  /// Eq. 19 is dropped and the rest renormalised), in [0, 1).
  double fast_prune_probability = 1e-6;
  /// At most this many source models are simulated per decision, > 0 (A7 in
  /// expected_entropy.cc). With more models above fast_prune_probability, this many
  /// draws are taken from them in proportion to p_k,i (systematic sampling, one stream per
  /// decision) and each drawn model's share of Eq. 19 is its count over the draws: an
  /// unbiased estimate of the sum over all of them at a cost that no longer grows with the
  /// number of sources. With this many or fewer the sum is exact, as before. The default
  /// keeps the paper configuration's Monte Carlo budget, 4 models x N draws of D~ per
  /// candidate, for any number of models (measured 2026-12-22 on the many64 set's first
  /// decision, every model at 1/64: 4.1 s with all 64 sources, 1.1 s with 16, 0.55-0.78 s
  /// with 8, 0.32-0.39 s with 4, against 29 ms for paper_box4's first decision).
  int fast_max_sources = 4;
  /// Skip F2 for a candidate that cannot be chosen: E[H+] >= 0, so its score
  /// H_k - E[H+] - cost is at most H_k - cost, and Algorithm 1 keeps only a score above
  /// I_max = 0; with cost >= H_k (every candidate once H_k = 0, as after identification
  /// with lambda = 0) u* is the same without evaluating it. Its expected entropy, gain and
  /// score are then NaN (not evaluated). The reference mode evaluates every candidate.
  bool fast_skip_unwinnable = true;

  /// The config names of `mode`.
  static EnumNames<Mode> ModeNames() {
    return {{{"fast", Mode::kFast}, {"reference", Mode::kReference}}};
  }
  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    constexpr int kMaxInt = std::numeric_limits<int>::max();
    a->Visit(NBV_NVP(mode), ModeNames());
    a->Visit(NBV_NVP(num_samples), Bounds{1, 1e6});
    a->Visit(NBV_NVP(seed));
    a->Visit(NBV_NVP(min_prediction_horizon_s), Bounds{0.0, kFiniteMax});
    a->Visit(NBV_NVP(fast_pose_samples), Bounds{1, kMaxInt});
    a->Visit(NBV_NVP(fast_uninformative_tolerance_nats), Bounds{0.0, kFiniteMax});
    a->Visit(NBV_NVP(fast_prune_probability), Bounds{0.0, 0.999});
    a->Visit(NBV_NVP(fast_max_sources), Bounds{1, kMaxInt});
    a->Visit(NBV_NVP(fast_skip_unwinnable));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists.
  void Validate() const;
};

/// The paper's information-gain next-best-view planner (Sec. III, Algorithm 1, F2): a
/// strategy that reads the recognition state (the MultiModelTracker, which runs F1) and
/// returns a decision. Owns its action space; its only state of its own is the decision
/// count that seeds each decision's draws.
class NextBestViewPlanner final : public ActionPlanner {
 public:
  /// Throws std::invalid_argument for invalid options or a null action space.
  NextBestViewPlanner(std::unique_ptr<ActionSpace> actions,
                      const NextBestViewPlannerOptions& options);

  /// calcPossibleControlActions: the action space's candidates from the robot state.
  std::vector<CandidateAction> CalcPossibleControlActions(const Odometry& odometry) const;
  /// F2 (calcExpectedEntropy): E[H+] (bits) for candidate `u`, Eq. (16)-(19), given the
  /// recognition state, drawing from `rng`.
  double CalcExpectedEntropy(const MultiModelTracker& state, const CandidateAction& u,
                             std::mt19937_64& rng) const;

  const ActionSpace& action_space() const { return *actions_; }
  const NextBestViewPlannerOptions& options() const { return options_; }
  void set_mode(NextBestViewPlannerOptions::Mode mode) { options_.mode = mode; }
  int num_decisions() const { return num_decisions_; }

 protected:
  /// Algorithm 1: H_k, candidates, E[H+] of each, u*. Each call uses fresh, deterministic
  /// draws (seed, decision count, candidate index).
  Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) override;
  std::string DoName() const override { return "information_gain"; }

 private:
  std::unique_ptr<ActionSpace> actions_;
  NextBestViewPlannerOptions options_;
  int num_decisions_ = 0;
};

/// Algorithm 1's selection rule: the first index with the largest score > 0, or -1 (a NaN
/// score is never chosen).
int SelectBestScore(const std::vector<double>& scores);

}  // namespace nbv
