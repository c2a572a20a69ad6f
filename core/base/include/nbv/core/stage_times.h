#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace nbv {

/// Wall time spent in named stages of a run (render, detection, F1, ...), accumulated
/// from std::chrono::steady_clock. A name may name its parent stage before a '/'
/// ("perception/detection" is part of "perception"); stages without a '/' are top-level
/// and do not overlap. Only reads the clock: code timed into it computes the same results
/// with or without it. Not thread-safe: one StageTimes per thread.
class StageTimes {
 public:
  using Clock = std::chrono::steady_clock;

  struct Stage {
    std::string name;
    Clock::duration total{};  ///< summed over every call
    long long calls = 0;
    double total_s() const { return std::chrono::duration<double>(total).count(); }
    /// Mean time per call (ms); 0 before the first call.
    double mean_ms() const { return calls > 0 ? 1e3 * total_s() / calls : 0.0; }
    /// "perception/detection" is top-level: false; "perception": true.
    bool top_level() const { return name.find('/') == std::string::npos; }
  };

  /// The index of stage `name`, registering it (with no calls yet) when new. Stages are
  /// listed in the order they were first registered: a stage timed by ScopedStageTimer is
  /// registered when its first call starts, so a parent precedes its parts.
  int Register(std::string_view name);
  /// One call of stage `index` (from Register) that took `elapsed`.
  void Add(int index, Clock::duration elapsed);
  /// The same by name (registering it when new).
  void Add(std::string_view name, Clock::duration elapsed);

  /// Every stage, in the order of first registration.
  const std::vector<Stage>& stages() const { return stages_; }
  /// The stage named `name`, or nullptr when none was registered.
  const Stage* Find(std::string_view name) const;
  /// Sum of the top-level stages (s).
  double TopLevelTotalS() const;

 private:
  std::vector<Stage> stages_;
};

/// Times one call of a stage from construction to destruction into `times`; does nothing
/// (not even read the clock) when `times` is null. `name` is copied on first registration.
class ScopedStageTimer {
 public:
  ScopedStageTimer(StageTimes* times, std::string_view name)
      : times_(times), index_(times != nullptr ? times->Register(name) : -1),
        start_(times != nullptr ? StageTimes::Clock::now() : StageTimes::Clock::time_point{}) {}
  ~ScopedStageTimer() {
    if (times_ != nullptr) times_->Add(index_, StageTimes::Clock::now() - start_);
  }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  StageTimes* times_;
  int index_;
  StageTimes::Clock::time_point start_;
};

}  // namespace nbv
