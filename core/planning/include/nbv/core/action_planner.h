#pragma once

#include <string>
#include <vector>

#include "nbv/core/action_space.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/odometry.h"

namespace nbv {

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

/// A strategy that decides where to look next: it reads the recognition state (owned by
/// the Agent, updated by F1) and the robot state and returns a Decision; it never changes
/// the recognition state. The information-gain planner (next_best_view_planner.h) and the
/// baselines (baseline_planners.h) implement it.
class ActionPlanner {
 public:
  virtual ~ActionPlanner() = default;
  /// Checks the result (candidates not empty, one score per candidate, chosen in range).
  /// Non-const: a strategy may keep state of its own (a random engine, a decision count).
  Decision Decide(const MultiModelTracker& state, const Odometry& odometry);
  std::string name() const { return DoName(); }

 protected:
  virtual Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) = 0;
  virtual std::string DoName() const = 0;
};

}  // namespace nbv
