#pragma once

// Sweeps on a Slurm cluster (`nbv sweep CONFIG --slurm`, `--collect`): an sbatch job array
// whose task K runs `nbv sweep CONFIG --shard K/N` on one sweep folder, an optional
// collect job that depends on it, and the merge of the shards' trials into summary.csv,
// summary.md and Fig. 4.
//
// The sweep folder, the nbv executable, the config, its model set and the trained
// database must be at the same absolute paths on the submitting host and on every compute
// node (a shared filesystem): the scripts name them by absolute path.

#include <string>
#include <vector>

#include "nbv/experiments/sweep.h"

namespace nbv::experiments {

/// `text` as one word for /bin/sh: unchanged when it has only characters the shell takes
/// literally ([A-Za-z0-9_@%+=:,./-]), otherwise in single quotes ('\'' for each quote).
std::string ShellQuote(const std::string& text);

/// What `nbv sweep --slurm` submits. Paths are made absolute by the caller.
struct SlurmSweepOptions {
  std::string nbv_executable;          ///< the `nbv` binary on the compute nodes
  std::string config_path;             ///< experiment config (absolute)
  std::string out_dir;                 ///< sweep folder (absolute; on the shared filesystem)
  std::vector<std::string> overrides;  ///< --set key=value, passed to every trial
  int trials_per_model = 5;
  int array_size = 1;                  ///< N: array tasks = shards (1 <= N <= trials)
  int jobs_per_task = 1;               ///< trials at once in one task (--cpus-per-task)
  std::string partition;               ///< empty: the cluster's default partition
  std::string time_limit;              ///< per array task (sbatch --time); empty: partition's
  std::string job_name = "nbv-sweep";
  std::vector<std::string> sbatch_args;  ///< further #SBATCH options (--account=..., --mem=...)
  bool keep_frames = false;
  bool figures = true;                 ///< the collect job draws Fig. 4
};

/// Throws std::invalid_argument naming the option when a value cannot go on an #SBATCH line
/// (empty where required, whitespace in a partition, time or name, a path not absolute) or
/// a count is out of range.
void ValidateSlurmSweepOptions(const SlurmSweepOptions& options);

/// The sbatch array script: #SBATCH lines (job name, --array=<array_spec>, one task of
/// jobs_per_task CPUs, partition and time when set, sbatch_args, the task logs in
/// out_dir/slurm/%A_%a.out), then task K running
/// `nbv sweep CONFIG --shard K/N --out DIR --trials T --jobs J --no-summary --no-train
/// --no-figures --set ...` with every word shell-quoted.
std::string SlurmArrayScript(const SlurmSweepOptions& options, const std::string& array_spec);

/// The collect job's script: starts after array job `array_job_id` ends, however its tasks
/// ended (--dependency=afterany), and runs `nbv sweep CONFIG --collect` on the sweep
/// folder (log: out_dir/slurm/collect_%j.out).
std::string SlurmCollectScript(const SlurmSweepOptions& options, const std::string& array_job_id);

/// The shell-quoted command line that merges the sweep: `nbv sweep CONFIG --collect --out
/// DIR --trials T --set ...` (and --no-figures when figures is off).
std::string CollectCommand(const SlurmSweepOptions& options);

/// The shell-quoted `nbv sweep CONFIG --slurm ...` that submits (or resubmits) the sweep
/// with these options; recorded in out_dir/slurm/command.txt for --collect to suggest.
std::string SubmitCommand(const SlurmSweepOptions& options, bool dependent_collect);

/// Task indices as an sbatch --array value: {1,2,3,5} -> "1-3,5".
std::string ArraySpec(const std::vector<int>& task_ids);

/// How far a sweep folder has got with a plan.
struct SweepProgress {
  std::vector<std::string> finished;  ///< trials/<id>/summary.json present
  std::vector<std::string> failed;    ///< trials/<id>.log present but no summary: failed,
                                      ///< killed (time limit, node failure) or running
  std::vector<std::string> not_run;   ///< neither: its task never started the trial
  int unfinished() const { return static_cast<int>(failed.size() + not_run.size()); }
};
SweepProgress CheckSweepProgress(const std::string& out_dir, const std::vector<TrialSpec>& plan);

/// The shards K of N (1-based) that hold at least one unfinished trial of the plan.
std::vector<int> UnfinishedShards(const std::string& out_dir, const std::vector<TrialSpec>& plan,
                                  int shard_count);

/// What a program printed and how it exited.
struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
/// Runs argv[0] (looked up on PATH) with no shell; throws std::runtime_error when it is
/// not on PATH (naming `what_for`) or cannot be started.
ProcessResult RunProgram(const std::vector<std::string>& argv, const std::string& what_for);

/// `sbatch --parsable SCRIPT`: the job id. Throws std::runtime_error naming the command
/// and what sbatch wrote on stderr when it fails or prints no job id.
std::string SubmitBatchScript(const std::string& script_path);

/// Whether squeue still lists the job (pending, running, completing). A job squeue no
/// longer knows is not queued; any other squeue failure throws.
bool JobInQueue(const std::string& job_id);

/// Waits until none of the jobs is in the queue, polling squeue every 1 s at first and at
/// most every max_poll_s; prints a line on stderr when the set of queued jobs changes.
void WaitForJobs(const std::vector<std::string>& job_ids, double max_poll_s = 15.0);

/// What SubmitSlurmSweep did.
struct SlurmSubmission {
  std::string array_job_id;          ///< empty when every trial had finished already
  std::string collect_job_id;        ///< when a collect job was asked for
  std::vector<int> tasks;            ///< array task ids (shards) submitted
  int trials = 0;                    ///< in the plan
  int finished_before = 0;           ///< of them, finished before this submission
  std::string array_script;          ///< out_dir/slurm/array.sh
};

/// Submits the plan's unfinished shards as one array job (out_dir/slurm/array.sh); with
/// `dependent_collect`, then a collect job after it (out_dir/slurm/collect.sh). Records
/// the job ids in out_dir/slurm/jobs.txt, the overrides and trial ids in
/// out_dir/slurm/plan.txt and the command line in out_dir/slurm/command.txt. Throws
/// std::runtime_error when a job of this sweep that was submitted before is still in the
/// queue (its tasks would run the same trials at once), when plan.txt records another plan
/// (other --trials or --set), or when sbatch fails.
SlurmSubmission SubmitSlurmSweep(const SlurmSweepOptions& options,
                                 const std::vector<TrialSpec>& plan, bool dependent_collect);

/// `nbv sweep --collect`: writes summary.csv and summary.md over the finished trials
/// (WriteSweepSummary), draws Fig. 4 unless `figures` is off (when any trial finished) and
/// returns the report: the Markdown table, the figures, the trials that failed (with their
/// logs) or never started, the sweep's jobs still queued, and how to rerun the unfinished
/// trials (out_dir/slurm/command.txt, else `resubmit_hint`). Throws std::runtime_error
/// when out_dir/slurm/plan.txt records other trials than `plan` (other --trials or --set).
struct CollectResult {
  SweepProgress progress;
  std::string report;
  std::vector<std::string> figures;
};
CollectResult CollectSweep(const std::string& out_dir, const std::vector<TrialSpec>& plan,
                           bool figures, const std::string& resubmit_hint);

}  // namespace nbv::experiments
