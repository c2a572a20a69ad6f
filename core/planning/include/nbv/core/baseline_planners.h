#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "nbv/core/action_space.h"
#include "nbv/core/model_database.h"
#include "nbv/core/action_planner.h"

namespace nbv {

/// Baselines the information-gain planner is compared with (issue 6). Each decides from
/// the same recognition state and action space; none computes an expected entropy, so
/// their Decision has NaN information gains and a one-hot score.

/// Moves to a candidate drawn uniformly among those that move the robot.
class RandomPlanner final : public ActionPlanner {
 public:
  /// Throws std::invalid_argument for a null action space.
  RandomPlanner(std::unique_ptr<ActionSpace> actions, std::uint64_t seed);

 protected:
  Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) override;
  std::string DoName() const override { return "random"; }

 private:
  std::unique_ptr<ActionSpace> actions_;
  std::mt19937_64 rng_;
};

/// Steps around the ring by a constant angle every decision (the candidate whose target
/// ring angle is nearest to the current angle + step).
class FixedSweepPlanner final : public ActionPlanner {
 public:
  /// Throws std::invalid_argument for a null action space or a step that is not finite
  /// or is zero.
  FixedSweepPlanner(std::unique_ptr<ActionSpace> actions, double step_rad);

 protected:
  Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) override;
  std::string DoName() const override { return "fixed_sweep"; }

 private:
  std::unique_ptr<ActionSpace> actions_;
  double step_rad_;
};

/// Greedy most-likely-model: move to where the currently most probable model's
/// distinguishing features (those the database's feature identities give to no other model)
/// would be seen best, from its pose estimate and view table — without expected entropy.
/// Score of a candidate = sum of the view table's detection probabilities of those
/// features at the candidate's relative pose. When every score is zero (no pose estimate
/// yet) it moves to the farthest candidate.
class GreedyMostLikelyPlanner final : public ActionPlanner {
 public:
  /// Keeps a reference to `database`.
  GreedyMostLikelyPlanner(const ModelDatabase& database, std::unique_ptr<ActionSpace> actions);
  /// Per model, whether each feature is distinguishing (for tests and logs).
  const std::vector<std::vector<bool>>& distinguishing() const { return distinguishing_; }

 protected:
  Decision DoDecide(const MultiModelTracker& state, const Odometry& odometry) override;
  std::string DoName() const override { return "greedy"; }

 private:
  const ModelDatabase* database_;
  std::unique_ptr<ActionSpace> actions_;
  std::vector<std::vector<bool>> distinguishing_;
};

}  // namespace nbv
