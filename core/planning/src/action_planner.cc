#include "nbv/core/action_planner.h"

#include <limits>

#include "nbv/core/check.h"

namespace nbv {

const CandidateAction& Decision::action() const {
  NBV_DEMAND(has_action(), "Decision::action: u* is NULL (no candidate has a positive score)");
  return candidates[chosen];
}

Decision ActionPlanner::Decide(const MultiModelTracker& state, const Odometry& odometry) {
  Decision d = DoDecide(state, odometry);
  NBV_DEMAND(!d.candidates.empty(), "planner '" + name() + "' returned no candidates");
  NBV_DEMAND(d.score.size() == d.candidates.size(),
             "planner '" + name() + "' returned a score count different from its candidates");
  NBV_DEMAND(d.information_gain_bits.size() == d.candidates.size(),
             "planner '" + name() + "' returned a gain count different from its candidates");
  NBV_DEMAND(d.chosen >= -1 && d.chosen < static_cast<int>(d.candidates.size()),
             "planner '" + name() + "' chose an index out of range");
  if (d.expected_entropy_bits.size() != d.candidates.size()) {
    d.expected_entropy_bits.assign(d.candidates.size(), std::numeric_limits<double>::quiet_NaN());
  }
  if (d.planner.empty()) d.planner = name();
  return d;
}

}  // namespace nbv
