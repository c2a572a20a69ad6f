#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/action_space.h"
#include "nbv/core/measurement.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/odometry.h"

namespace nbv {
namespace internal {
struct FeatureIdentities;
}  // namespace internal

/// One planning decision (Algorithm 1). Fig. 3 plots information_gain_bits around the ring.
struct Decision {
  /// Index of u* in `candidates`; -1 means u* = NULL (no candidate has a positive score,
  /// Algorithm 1 lines 2-3): keep observing from where the robot is.
  int chosen = -1;
  std::vector<CandidateAction> candidates;
  std::vector<double> information_gain_bits;   ///< I_u = H_k - E[H+] per candidate (bits)
  std::vector<double> expected_entropy_bits;   ///< E[H+] per candidate (bits), NaN if unused
  std::vector<double> score;                   ///< gain - cost; argmax is u*
  double current_entropy_bits = 0.0;           ///< H_k
  std::string planner;                         ///< name of the planner that decided

  bool has_action() const { return chosen >= 0; }
  /// u*; aborts when !has_action().
  const CandidateAction& action() const;
};

/// What decides where to look next. The information-gain planner implements it; baseline
/// planners (random, fixed sweep, greedy most-likely model) can be added beside it. Every
/// planner sees the same recognition state and robot state.
class ActionPlanner {
 public:
  virtual ~ActionPlanner() = default;
  /// Checks the result (candidates not empty, one score per candidate, chosen in range).
  Decision Decide(const MultiModelTracker& state, const Odometry& odometry);
  std::string name() const { return DoName(); }

 protected:
  virtual Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) = 0;
  virtual std::string DoName() const = 0;
};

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
  /// particles of bel_k+1,i (systematic resampling), > 0.
  int fast_pose_samples = 4;
  /// Feature identities whose log-likelihood contribution differs by less than this
  /// (nats) across all models carry no information and are skipped, >= 0.
  double fast_uninformative_tolerance_nats = 1e-6;
  /// Models with p_k,i below this are not simulated as the source of D~ (their share of
  /// Eq. 19 is dropped and the rest renormalised), in [0, 1).
  double fast_prune_probability = 1e-6;

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// The paper's information-gain next-best-view planner (Sec. III, Algorithm 1, F1, F2).
/// Owns the recognition state (one pose filter per model, model probabilities) and an
/// action space.
class NextBestViewPlanner : public ActionPlanner {
 public:
  /// Keeps a reference to `database`. Throws std::invalid_argument for invalid options, an
  /// invalid database (e.g. priors) or a null action space.
  NextBestViewPlanner(const ModelDatabase& database, std::unique_ptr<ActionSpace> actions,
                      const NextBestViewPlannerOptions& options,
                      const MultiModelTrackerOptions& tracker_options);
  ~NextBestViewPlanner() override;

  /// F1 (calcCurrentEntropy): updates every model's filter and probability with D_k taken
  /// at X_WC (time = D_k.stamp_s); returns H_k (bits).
  double CalcCurrentEntropy(const Measurement& D_k, const Eigen::Isometry3d& X_WC);
  /// calcPossibleControlActions: the action space's candidates from the robot state.
  std::vector<CandidateAction> CalcPossibleControlActions(const Odometry& odometry) const;
  /// F2 (calcExpectedEntropy): E[H+] (bits) for candidate `u`, Eq. (16)-(19), given the
  /// recognition state, drawing from `rng`.
  double CalcExpectedEntropy(const MultiModelTracker& state, const CandidateAction& u,
                             std::mt19937_64& rng) const;
  /// Algorithm 1 on the planner's own state: H_k, candidates, E[H+] of each, u*. Each
  /// call uses fresh, deterministic draws (seed, decision count, candidate index).
  Decision SelectAction(const Odometry& odometry);

  const MultiModelTracker& tracker() const { return tracker_; }
  MultiModelTracker& mutable_tracker() { return tracker_; }
  const ActionSpace& action_space() const { return *actions_; }
  const NextBestViewPlannerOptions& options() const { return options_; }
  void set_mode(NextBestViewPlannerOptions::Mode mode) { options_.mode = mode; }
  int num_decisions() const { return num_decisions_; }

 protected:
  Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) override;
  std::string DoName() const override { return "information_gain"; }

 private:
  const ModelDatabase* database_;
  std::unique_ptr<ActionSpace> actions_;
  NextBestViewPlannerOptions options_;
  MultiModelTracker tracker_;
  // Cross-model feature correspondences (fast path), computed once at construction.
  std::unique_ptr<internal::FeatureIdentities> identities_;
  int num_decisions_ = 0;

  const internal::FeatureIdentities& IdentitiesFor(const MultiModelTracker& state,
                                                   std::unique_ptr<internal::FeatureIdentities>*
                                                       scratch) const;
};

/// Algorithm 1's selection rule: the first index with the largest score > 0, or -1.
int SelectBestScore(const std::vector<double>& scores);

}  // namespace nbv
