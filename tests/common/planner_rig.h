#pragma once

#include <memory>

#include "nbv/core/action_space.h"
#include "nbv/core/model_database.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/next_best_view_planner.h"

namespace nbv::test {

/// The recognition state and the information-gain planner that reads it, as the Agent
/// holds them: tests feed frames to `tracker` (F1) and ask `planner` for decisions.
struct PlannerRig {
  PlannerRig(const ModelDatabase& database, std::unique_ptr<ActionSpace> actions,
             const NextBestViewPlannerOptions& planner_options,
             const MultiModelTrackerOptions& tracker_options)
      : tracker(database, tracker_options), planner(std::move(actions), planner_options) {}

  /// Algorithm 1 on the rig's state.
  Decision SelectAction(const Odometry& odometry) { return planner.Decide(tracker, odometry); }

  MultiModelTracker tracker;
  NextBestViewPlanner planner;
};

}  // namespace nbv::test
