#include "nbv/core/baseline_planners.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "nbv/core/pose6.h"

namespace nbv {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A Decision that picks `chosen` among `candidates` with no information-gain estimate.
Decision OneHot(std::vector<CandidateAction> candidates, int chosen, const std::string& name,
                const MultiModelTracker& state, std::vector<double> score = {}) {
  Decision d;
  const size_t n = candidates.size();
  d.candidates = std::move(candidates);
  d.information_gain_bits.assign(n, kNaN);
  d.expected_entropy_bits.assign(n, kNaN);
  if (score.empty()) {
    score.assign(n, 0.0);
    if (chosen >= 0) score[chosen] = 1.0;
  }
  d.score = std::move(score);
  d.chosen = chosen;
  d.current_entropy_bits = state.entropy_bits();
  d.planner = name;
  return d;
}

std::unique_ptr<ActionSpace> Require(std::unique_ptr<ActionSpace> actions, const char* who) {
  if (!actions) throw std::invalid_argument(std::string(who) + ": action space is null");
  return actions;
}

}  // namespace

RandomPlanner::RandomPlanner(std::unique_ptr<ActionSpace> actions, std::uint64_t seed)
    : actions_(Require(std::move(actions), "RandomPlanner")), rng_(seed) {}

Decision RandomPlanner::DoDecide(const MultiModelTracker& state, const Odometry& odometry) {
  std::vector<CandidateAction> candidates = actions_->Candidates(odometry);
  std::vector<int> moving;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].travel_m > 1e-9) moving.push_back(static_cast<int>(i));
  }
  int chosen = 0;
  if (!moving.empty()) {
    std::uniform_int_distribution<size_t> pick(0, moving.size() - 1);
    chosen = moving[pick(rng_)];
  }
  return OneHot(std::move(candidates), chosen, DoName(), state);
}

FixedSweepPlanner::FixedSweepPlanner(std::unique_ptr<ActionSpace> actions, double step_rad)
    : actions_(Require(std::move(actions), "FixedSweepPlanner")), step_rad_(step_rad) {
  if (!std::isfinite(step_rad) || step_rad == 0.0) {
    throw std::invalid_argument("FixedSweepPlanner: step_rad = " + std::to_string(step_rad) +
                                " must be finite and non-zero");
  }
}

Decision FixedSweepPlanner::DoDecide(const MultiModelTracker& state, const Odometry& odometry) {
  std::vector<CandidateAction> candidates = actions_->Candidates(odometry);
  const double goal = odometry.ring_angle_rad + step_rad_;
  int chosen = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double miss = std::abs(AngleDifference(candidates[i].ring.target_angle_rad, goal));
    if (miss < best - 1e-12) {
      best = miss;
      chosen = static_cast<int>(i);
    }
  }
  return OneHot(std::move(candidates), chosen, DoName(), state);
}

GreedyMostLikelyPlanner::GreedyMostLikelyPlanner(const ModelDatabase& database,
                                                 std::unique_ptr<ActionSpace> actions)
    : database_(&database),
      actions_(Require(std::move(actions), "GreedyMostLikelyPlanner")) {
  distinguishing_.resize(database.num_models());
  for (int i = 0; i < database.num_models(); ++i) {
    for (int f = 0; f < database.model(i).num_features(); ++f) {
      distinguishing_[i].push_back(!database.IsSharedWithAnotherModel(i, f));
    }
  }
}

Decision GreedyMostLikelyPlanner::DoDecide(const MultiModelTracker& state,
                                           const Odometry& odometry) {
  std::vector<CandidateAction> candidates = actions_->Candidates(odometry);
  const std::vector<double> p = state.belief().Probabilities();
  int best_model = 0;
  for (int i = 1; i < static_cast<int>(p.size()); ++i) {
    if (p[i] > p[best_model]) best_model = i;
  }
  std::vector<double> score(candidates.size(), 0.0);
  if (state.filter(best_model).initialized()) {
    const Eigen::Isometry3d X_WO = state.filter(best_model).Mean().ToIsometry();
    const ViewTable& table = database_->model(best_model).view_table;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Eigen::Isometry3d X_CO = candidates[c].X_WC.inverse() * X_WO;
      for (const ViewEntry& e : table.Lookup(X_CO)) {
        if (distinguishing_[best_model][e.feature]) score[c] += e.detect_probability;
      }
    }
  }
  int chosen = 0;
  for (size_t c = 1; c < score.size(); ++c) {
    if (score[c] > score[chosen]) chosen = static_cast<int>(c);
  }
  if (score[chosen] <= 0.0) {
    // Nothing distinguishing is predicted anywhere (no pose estimate yet): look from the
    // farthest candidate, the view most unlike the current one.
    for (size_t c = 1; c < candidates.size(); ++c) {
      if (candidates[c].travel_m > candidates[chosen].travel_m) chosen = static_cast<int>(c);
    }
  }
  return OneHot(std::move(candidates), chosen, DoName(), state, score);
}

}  // namespace nbv
