#pragma once

#include <string>
#include <vector>

#include "nbv/core/agent_records.h"
#include "nbv/core/name_value.h"

namespace nbv::experiments {

/// stop: — when a run ends besides duration_s (and Ctrl-C).
struct StopRuleOptions {
  enum class Rule {
    kDuration,    ///< run to duration_s (`nbv run`'s default: paper_box4 as the paper ran it)
    kIdentified,  ///< also stop once some model has held P >= threshold for hold_s
  };
  Rule rule = Rule::kDuration;
  /// kIdentified: how long one model must have held P >= planner.identify_threshold
  /// without dropping below it (s of the backend's clock, from its first such frame).
  double hold_s = 5.0;

  /// The `stop:` keys (name_value.h).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(rule), EnumNames<Rule>{{{"duration", Rule::kDuration},
                                             {"identified", Rule::kIdentified}}});
    a->Visit(NBV_NVP(hold_s), Bounds{0.0, 1e6});
  }
};

/// Why a run ended, as summary.json's `ended_by` writes it.
enum class RunEnd {
  kDuration,        ///< "duration": the clock passed duration_s (or a recording ended)
  kIdentifiedHold,  ///< "identified_hold": the stopping rule (StopRuleOptions::kIdentified)
  kInterrupted,     ///< "interrupted": a signal (Ctrl-C) stopped it
  kFault,           ///< "fault": the robot failed mid-run (MobileBase::fault_message, or the
                    ///< hw backend threw); RunSummary::fault says how
};
std::string ToString(RunEnd end);

/// The stopping rule, fed every frame's record in order. It reads only the model
/// probabilities the agent reports (no ground truth), so it stops a robot as it stops a
/// simulation, whichever model holds — right or wrong. A run it stops is the prefix of the
/// unstopped run up to the frame it met (same frames, decisions and draws).
class StopRule {
 public:
  /// `identify_threshold` in (0, 1]: planner.identify_threshold. Throws
  /// std::invalid_argument naming a bad threshold or hold_s.
  StopRule(const StopRuleOptions& options, double identify_threshold);

  /// Takes in the next frame; true once the rule is met (and from then on).
  bool Observe(const FrameRecord& frame);
  bool met() const { return held_model_ >= 0; }
  /// The model that held P >= threshold for hold_s; -1 until the rule is met.
  int held_model() const { return held_model_; }

 private:
  StopRuleOptions options_;
  double threshold_;
  /// Per model: the stamp of the first frame of its current run of frames at or above
  /// the threshold; NaN when its last frame was below.
  std::vector<double> since_s_;
  int held_model_ = -1;
};

}  // namespace nbv::experiments
