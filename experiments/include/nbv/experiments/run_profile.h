#pragma once

#include <string>

#include "nbv/core/stage_times.h"

namespace nbv::experiments {

/// Where a run's wall time went: the stages timed into a StageTimes (the agent's camera,
/// perception, f1, frame_record and decisions, the simulator's camera/physics and
/// camera/render, the runner's setup, records, summary and figures) over wall_s, the
/// whole run. "other" is wall_s less the top-level stages: what no stage timed.
struct RunProfile {
  StageTimes stages;
  double wall_s = 0.0;
};

/// The `profile` object of summary.json: "wall_s", then per stage (in StageTimes order,
/// then "other") one line {"total_s", "calls", "mean_ms", "share"}, share = total_s / wall_s.
/// Each line starts with `indent` spaces; the braces of the object are the caller's.
std::string ProfileJson(const RunProfile& profile, int indent);

/// The same as a text table for a terminal (`nbv run --profile`): a stage's parts
/// indented under it, shares in percent of wall_s.
std::string ProfileTable(const RunProfile& profile);

}  // namespace nbv::experiments
