#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nbv/core/action_space.h"
#include "nbv/core/backend.h"
#include "nbv/core/model_set.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/training.h"
#include "nbv/hw/hw_backend.h"
#include "nbv/sim/sim_options.h"

namespace nbv::experiments {

/// The planner kinds a config can name (issue 6: the information-gain planner and three
/// baselines to compare it with).
inline constexpr const char* kPlannerKinds[] = {"information_gain", "random", "fixed_sweep",
                                                "greedy"};

/// planner: — how the agent decides where to look next, and the recognition state it
/// decides on. Fields map onto the option structs of core (see LoadExperimentConfig).
struct PlannerConfig {
  std::string kind = "information_gain";
  /// Planners a sweep compares (each model true, each of these deciding).
  std::vector<std::string> compare = {"information_gain", "random", "fixed_sweep", "greedy"};
  double fixed_sweep_step_rad = 1.0471975511965976;  ///< fixed_sweep: pi/3 per decision
  double identify_threshold = 0.95;  ///< P(true) at which a model counts as identified
  int settle_frames = 2;             ///< frames to take in after an action before planning
  RingActionSpaceOptions ring;       ///< candidates, speed, action cost (X_BC from backend)
  NextBestViewPlannerOptions nbv;    ///< Monte Carlo samples, reference/fast mode, seed
  MultiModelTrackerOptions tracker;  ///< particles, noise, matcher, probability floor
};

/// A whole experiment, loaded from one YAML file (experiments/configs/*.yaml). The same
/// file runs on every backend: `sim:` is read only in simulation, `hw:` only on hardware.
struct ExperimentConfig {
  std::string source_path;    ///< the YAML file (absolute)
  std::string resolved_yaml;  ///< every key with its value in force, after --set
  ModelSet model_set;
  std::string database_path;  ///< trained model database (built by `nbv train`)
  int true_model = -1;        ///< index into model_set (simulation; -1 on hardware)
  std::uint64_t seed = 1;
  double duration_s = 300.0;
  BackendKind backend = BackendKind::kSim;
  std::string replay_dir;     ///< replay: the recording to rerun
  std::string calibration_path;
  StereoCalibration calibration;
  double camera_rate_hz = 5.0;
  double ring_radius_m = 1.0;
  PlannerConfig planner;
  TrainingOptions training;   ///< the training phase (when the database must be built)
  sim::SimOptions sim;        ///< complete simulator options (model set, seed, ring, camera)
  hw::HwBackendOptions hw;   ///< the robot and camera on hardware (hw: section)
  /// `nbv train` on hardware (hw.training): the operator places each model at the ring
  /// centre, the robot drives round to the training views.
  struct HwTraining {
    double object_height_m = 0.10;  ///< O above the floor on the real rig (turntable top, m)
    double speed_mps = 0.15;        ///< along the ring between training views (m/s)
    int settle_frames = 3;          ///< frames grabbed after each drive before the view
  } hw_training;
};

/// Loads `path`, applying each "dotted.key=value" of `overrides` first (as `nbv run --set`),
/// and validates everything. Relative paths resolve against the config file's folder.
/// Throws std::runtime_error naming the file, line, key, bad value and what is allowed.
ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides = {});

}  // namespace nbv::experiments
