#pragma once

#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "nbv/core/action_space.h"
#include "nbv/core/backend.h"
#include "nbv/core/bounds_check.h"
#include "nbv/core/detection_region.h"
#include "nbv/core/model_set.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/name_value.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/ring_training_stage.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/training.h"
#include "nbv/experiments/stop_rule.h"
#include "nbv/hw/hw_backend.h"
#include "nbv/sim/sim_options.h"

namespace nbv::experiments {

/// The planner kinds a config can name (issue 6: the information-gain planner and three
/// baselines to compare it with).
inline constexpr const char* kPlannerKinds[] = {"information_gain", "random", "fixed_sweep",
                                                "greedy"};

/// planner: — how the agent decides where to look next, and the recognition state it
/// decides on. One flat section over the option structs of core; Serialize names each
/// key and the core field it sets.
struct PlannerConfig {
  std::string kind = "information_gain";
  /// Planners a sweep compares (each model true, each of these deciding).
  std::vector<std::string> compare = {"information_gain", "random", "fixed_sweep", "greedy"};
  double fixed_sweep_step_rad = 1.0471975511965976;  ///< fixed_sweep: pi/3 per decision
  double identify_threshold = 0.95;  ///< P(true) at which a model counts as identified
  int settle_frames = 2;             ///< frames to take in after an action before planning
  /// Candidates, speed (0.25 m/s in a config), action cost (X_BC from the backend).
  RingActionSpaceOptions ring = [] {
    RingActionSpaceOptions r;
    r.speed_mps = 0.25;
    return r;
  }();
  NextBestViewPlannerOptions nbv;    ///< Monte Carlo samples, reference/fast mode, seed
  MultiModelTrackerOptions tracker;  ///< particles, noise, matcher, probability floor
  /// planner.roi: detect features only where the belief predicts the object (the agent's
  /// DetectionRegionOptions; off by default).
  DetectionRegionOptions roi;

  /// The `planner:` keys (name_value.h) and what a config may ask for.
  template <typename Archive>
  void Serialize(Archive* a) {
    const Choices kinds{
        std::vector<std::string>(std::begin(kPlannerKinds), std::end(kPlannerKinds))};
    a->Visit(NBV_NVP(kind), kinds);
    a->Visit(NBV_NVP(compare), kinds);
    a->Visit(NBV_NVP(fixed_sweep_step_rad), Bounds{1e-3, 2 * 3.14159265358979323846});
    a->Visit(NBV_NVP(identify_threshold), Bounds{0.5, 1.0});
    a->Visit(NBV_NVP(settle_frames), Bounds{0, 1000});
    // Each flat key sets a field of a core option struct and takes that field's range
    // from the struct's own Serialize (BoundsOf), the one place it is written.
    // Action space (Sec. IV-A: a discrete set of positions along the ring).
    VisitWithRangeOf(a, "candidates", ring, ring.num_positions);
    VisitWithRangeOf(a, "speed_mps", ring, ring.speed_mps);
    VisitWithRangeOf(a, "action_cost_lambda", ring, ring.cost_per_m);
    a->Visit(MakeNameValue("include_current", &ring.include_current));
    // F2 (Eq. 16-19).
    VisitWithRangeOf(a, "monte_carlo_samples", nbv, nbv.num_samples);
    VisitWithRangeOf(a, "max_source_models", nbv, nbv.fast_max_sources);
    a->Visit(MakeNameValue("mode", &nbv.mode), NextBestViewPlannerOptions::ModeNames());
    // Pose filters (Eq. 11-13) and measurement model.
    PoseFilterOptions& f = tracker.filter;
    VisitWithRangeOf(a, "particles", f, f.num_particles);
    VisitWithRangeOf(a, "motion_sigma_per_sqrt_s", f, f.motion_sigma_per_sqrt_s);
    VisitWithRangeOf(a, "min_step_sigma", f, f.min_step_sigma);
    VisitWithRangeOf(a, "init_spread", f, f.init_spread);
    a->Visit(MakeNameValue("reinitialize_when_lost", &f.reinitialize_when_lost));
    a->Visit(MakeNameValue("regularize_resampling", &f.regularize));
    a->Visit(MakeNameValue("progressive_correction", &f.progressive_correction));
    VisitWithRangeOf(a, "correction_ess_fraction", f, f.correction_ess_fraction);
    VisitWithRangeOf(a, "max_correction_steps", f, f.max_correction_steps);
    // How much independent evidence a frame carries (EvidenceWeightOptions) and the
    // random-walk intensity estimated from the tracked motion (MotionNoiseEstimator).
    EvidenceWeightOptions& ev = tracker.evidence;
    a->Visit(MakeNameValue("evidence_weighting", &ev.enabled));
    VisitWithRangeOf(a, "frame_position_sigma_m", ev, ev.frame_position_sigma_m);
    VisitWithRangeOf(a, "pose_frame_position_sigma_m", ev, ev.pose_frame_position_sigma_m);
    VisitWithRangeOf(a, "view_correlation_angle_rad", ev, ev.view_correlation_angle_rad);
    VisitWithRangeOf(a, "view_correlation_time_s", ev, ev.view_correlation_time_s);
    a->Visit(MakeNameValue("adapt_motion_noise", &tracker.adapt_motion_noise));
    MotionNoiseEstimatorOptions& mn = tracker.motion_noise;
    VisitWithRangeOf(a, "initial_motion_sigma_per_sqrt_s", mn, mn.initial_sigma_per_sqrt_s);
    VisitWithRangeOf(a, "initial_motion_weight_s", mn, mn.initial_weight_s);
    a->Visit(MakeNameValue("motion_subtract_estimate_variance", &mn.subtract_estimate_variance));
    MeasurementModelOptions& m = tracker.measurement;
    VisitWithRangeOf(a, "outlier_probability", m, m.outlier_probability);
    VisitWithRangeOf(a, "model_point_sigma_m", m, m.model_point_sigma_m);
    a->Visit(MakeNameValue("negative_information", &m.negative_information));
    a->Visit(MakeNameValue("pose_negative_information", &tracker.pose_negative_information));
    a->Visit(MakeNameValue("pose_common_mode_marginal", &tracker.pose_common_mode_marginal));
    a->Visit(MakeNameValue("share_identical_terms", &tracker.share_identical_terms));
    a->Visit(MakeNameValue("laplace_initial_proposal", &tracker.laplace_initial_proposal));
    ModelMatcherOptions& mm = tracker.matcher;
    a->Visit(MakeNameValue("matcher", &mm.method), ModelMatcherOptions::MethodNames());
    VisitWithRangeOf(a, "matcher_checks", mm, mm.max_checks);
    VisitWithRangeOf(a, "probability_floor", tracker, tracker.probability_floor);
    a->Visit(NBV_NVP(roi));
  }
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
  /// stop: — end the run before duration_s once a model has held P >= identify_threshold
  /// (rule: identified, for sweeps) or not (rule: duration, the default).
  StopRuleOptions stop;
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
    /// The drive between training views: speed and settle frames are keys, the ring
    /// radius and the model names the experiment's (ShareExperimentValues).
    RingTrainingStageOptions stage;

    /// The `hw.training:` keys; the stage's take their range from its Serialize.
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(NBV_NVP(object_height_m), Bounds{0.0, 3.0});
      VisitWithRangeOf(a, "speed_mps", stage, stage.speed_mps);
      VisitWithRangeOf(a, "settle_frames", stage, stage.settle_frames);
    }
  } hw_training;
};

/// Loads `path`, applying each "dotted.key=value" of `overrides` first (as `nbv run --set`),
/// and validates everything. Each section is read through its struct's Serialize
/// (name_value.h): planner: PlannerConfig, sim: sim::SimOptions, training: TrainingOptions,
/// hw: hw::HwBackendOptions and HwTraining; the bounds listed there are the ranges.
/// Relative paths resolve against the config file's folder.
/// Throws std::runtime_error naming the file, line, key, bad value and what is allowed.
ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides = {});

}  // namespace nbv::experiments
