#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nbv::experiments {

/// One trial of a sweep: which model is shown, which planner decides, which seed.
struct TrialSpec {
  int index = 0;             ///< position in the full, unsharded trial list
  std::string true_model;
  std::string planner;
  std::uint64_t seed = 0;
  std::string id() const;    ///< "<model>__<planner>__s<seed>", the trial's folder name
};

/// Every trial of a sweep, in a fixed order: for each planner, for each model, seeds
/// base_seed, base_seed + 1, ... (trials_per_model of them).
std::vector<TrialSpec> PlanTrials(const std::vector<std::string>& models,
                                  const std::vector<std::string>& planners,
                                  int trials_per_model, std::uint64_t base_seed);

/// "K/N" (1 <= K <= N): trial i belongs to shard K when i % N == K - 1, so the N shards
/// partition the trials with no overlap. Throws std::invalid_argument naming the text.
struct Shard {
  int index = 1;
  int count = 1;
  bool Contains(int trial_index) const { return trial_index % count == index - 1; }
};
Shard ParseShard(const std::string& text);

struct SweepOptions {
  std::string config_path;               ///< experiment config (paper_sweep.yaml)
  std::string out_dir;                   ///< sweep folder: trials/<id>/, summary.csv, summary.md
  std::string nbv_executable;            ///< the `nbv` binary that runs one trial
  std::vector<std::string> overrides;    ///< --set key=value passed to every trial
  int trials_per_model = 5;
  int jobs = 1;                          ///< trials run at once (processes)
  Shard shard;
  /// Trials keep their frames for `nbv view` (nbv run --keep-frames); off by default: a
  /// sweep's images would be a few MB per trial.
  bool keep_frames = false;
  /// Write summary.csv and summary.md when the shard is done. Off for the tasks of a
  /// cluster array (nbv sweep --no-summary), which share one folder: `--collect` merges.
  bool write_summary = true;
};

struct SweepResult {
  int planned = 0;   ///< trials in this shard
  int skipped = 0;   ///< already finished (summary.json present): resumed
  int launched = 0;
  int failed = 0;    ///< exited non-zero; its log is trials/<id>.log
};

/// Runs the shard's unfinished trials as `nbv run` processes, `jobs` at a time, then
/// (unless write_summary is off) writes summary.csv and summary.md over every finished
/// trial found in out_dir.
SweepResult RunSweep(const SweepOptions& options, const std::vector<TrialSpec>& trials);

/// Aggregates out_dir/trials/*/summary.json into out_dir/summary.csv (one row per trial)
/// and out_dir/summary.md (per planner: identification rate, mean and median decisions
/// and time to P(true) >= threshold, mean pose errors; then the share of trials whose
/// first identification was correct, the number in which a wrong model reached the
/// threshold, the mean max_wrong_probability, the mean NEES pooled over all trials'
/// tracked frames and its 95% band). Returns the Markdown table.
std::string WriteSweepSummary(const std::string& out_dir);

}  // namespace nbv::experiments
