#pragma once

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/core/backend.h"
#include "nbv/core/ring_training_stage.h"
#include "nbv/core/model_database.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/run_summary.h"

namespace nbv::experiments {

/// How `nbv run` runs one experiment.
struct RunOptions {
  std::string out_dir;          ///< the run directory (created; must not hold a finished run)
  bool figures = true;          ///< draw fig2.png and fig3.png with experiments/plot/nbv_figures.py
  bool progress = true;         ///< a progress line on stderr
  /// Record what the agent reads from the backend into this folder (hw/recording.h), so
  /// that `--backend replay --set replay.dir=...` reruns the planner on it. Empty: no.
  std::string record_dir;
  /// Keep every frame's left image and measured features for the run viewer (FrameKeeper:
  /// frames/, features.csv, frame_details.csv), whatever the backend.
  bool keep_frames = true;
  /// Time the run's stages (RunProfile: render, physics, detection, stereo and database
  /// matching, F1, decisions, records, figures) into summary.json's `profile`. Timing
  /// changes no result; off: `profile` is null.
  bool profile = true;
};

/// What a finished (or interrupted) run produced.
struct RunOutcome {
  RunSummary summary;
  std::string out_dir;
  std::vector<std::string> figures;  ///< paths of the figures drawn
};

/// The backend the config names: sim (SimBackend from config.sim), hw or replay.
/// Throws std::runtime_error naming the backend when it cannot be created.
std::unique_ptr<Backend> MakeBackend(const ExperimentConfig& config);

/// Thrown when `stop` turned true before a run started (while the model database was being
/// trained): nothing was saved and no run directory was written.
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws std::runtime_error naming `path` when a model database cannot be written there:
/// it is a directory, or its folder cannot be created or written. Called before training,
/// so that a bad path fails at once instead of after the training.
void CheckDatabaseOutputPath(const std::string& path);

/// The training phase for the config's model set with config.training's viewpoints, saved
/// to `out_path` (checked first, CheckDatabaseOutputPath); progress on stderr when
/// `verbose`. Backend sim: the simulator's training stage with noise-free views. Backend
/// hw: the robot on its ring (TrainDatabaseOnRing on MakeBackend(config), the operator
/// prompted on stderr and confirming with Enter). When `stop` turns true training ends
/// after the current view with RunInterrupted. Throws std::runtime_error for the replay
/// backend.
ModelDatabase TrainDatabase(const ExperimentConfig& config, const std::string& out_path,
                            bool verbose, const std::atomic<bool>* stop = nullptr);

/// config.training with the object where the operator puts it on the real rig: O at the
/// ring centre, hw.training.object_height_m above the floor, unturned.
TrainingOptions RingTrainingOptions(const ExperimentConfig& config);

/// Training on a robot confined to the ring (MakeRingTrainingStage on `backend`): every
/// view of RingTrainingOptions(config) is checked to be reachable first (std::invalid_argument
/// naming the keys to set otherwise), then `prompt` asks the operator to place each model.
ModelDatabase TrainDatabaseOnRing(const ExperimentConfig& config, const std::string& out_path,
                                  bool verbose, Backend& backend, const OperatorPrompt& prompt,
                                  const std::atomic<bool>* stop = nullptr);

/// Prints the instruction on stderr and waits for a line on stdin; throws
/// std::runtime_error when stdin is closed.
OperatorPrompt StdinOperatorPrompt();

/// The trained model database for the config's model set: loaded from
/// config.database_path when it was built from this model set (and, in simulation, with
/// these training options), otherwise trained on the config's backend (the simulator's
/// training stage) and saved there first. The database is used as loaded: training wrote
/// everything a run needs (its cross-model feature identities included). Off simulation a
/// database that is missing or unusable is an error (no training is announced). `stop`:
/// as for TrainDatabase.
ModelDatabase PrepareDatabase(const ExperimentConfig& config, bool verbose,
                              const std::atomic<bool>* stop = nullptr);

/// The planner config.planner.kind names (information_gain or a baseline), deciding over
/// the config's ring action space with the camera mount X_BC. Throws std::runtime_error
/// for an unknown kind.
std::unique_ptr<ActionPlanner> MakePlanner(const ExperimentConfig& config,
                                           const ModelDatabase& database,
                                           const Eigen::Isometry3d& X_BC);

/// Runs the experiment: database, backend, the Agent loop until duration_s, until the
/// config's stopping rule is met (config.stop: a model has held P >= identify_threshold
/// for stop.hold_s) or until `stop` turns true (Ctrl-C), writing the run directory as it
/// goes, then summary.json (with `ended_by` and, when options.profile, the `profile`) and
/// the figures (summary.json is written again after them, with their time in the profile).
/// The robot is stopped on every way out. A robot fault ends the run at the next frame
/// (MobileBase::fault_message) or at the action the base refuses (on the hw backend an
/// exception from the agent loop): the run directory is still finished, with summary.json's
/// ended_by "fault" and `fault` the message, then std::runtime_error (or that exception)
/// is thrown, naming it (no figures).
/// Throws RunInterrupted when `stop` turns true before the agent starts (during the
/// automatic training).
RunOutcome RunExperiment(const ExperimentConfig& config, const RunOptions& options,
                         const std::atomic<bool>* stop = nullptr);
/// The same on a backend the caller made (an emulated rig, a custom robot).
RunOutcome RunExperiment(const ExperimentConfig& config, const RunOptions& options,
                         std::unique_ptr<Backend> backend, const std::atomic<bool>* stop);

/// Draws a run's (mode "run") or a sweep's (mode "sweep") figures with Debian's python3 and
/// matplotlib; returns the PNG paths it printed. Throws std::runtime_error when the
/// script fails or /usr/bin/python3 is missing.
std::vector<std::string> DrawFigures(const std::string& mode, const std::string& dir);

}  // namespace nbv::experiments
