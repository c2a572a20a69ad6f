#pragma once

#include <memory>

#include <Eigen/Geometry>

#include "nbv/core/backend.h"
#include "nbv/core/stage_times.h"
#include "nbv/core/training_stage.h"
#include "nbv/sim/sim_options.h"
#include "nbv/sim/stereo_renderer.h"

namespace nbv::sim {

/// The simulated robot: a deterministic Bullet world (ground, turntable base with the true
/// model on it, the ER-1 as a differential drive with velocity-driven wheels) and the
/// stereo head rendered off-screen. Time is simulated: `camera().Grab()` advances physics,
/// operator and ring follower by one camera period (1 / camera_rate_hz) and renders the
/// pair seen at the end of it, with seeded pixel noise. `base().Execute()` starts a
/// RingAction, run by the shared nbv::RingFollower. TrueX_WO / TrueX_WB are exact.
/// Same options (and seed) give the same images and poses byte for byte.
class SimBackend final : public Backend {
 public:
  /// Throws std::invalid_argument for bad options and std::runtime_error naming the file
  /// when a mesh, texture, calibration or waypoint file cannot be read.
  explicit SimBackend(const SimOptions& options);
  ~SimBackend() override;

  /// Advances the world by `duration_s` (rounded to whole physics steps) without
  /// rendering: physics, operator, ring follower, odometry.
  void Advance(double duration_s);
  /// The ground truth of the last Grab(): the clean (noise-free) images and, when
  /// options().render_ground_truth, depth and labels of the left view. Labels:
  /// kLabelObject, kLabelTurntable, kLabelRobot, kLabelGround; 0 = sky.
  const RenderedStereo& last_render() const;
  /// Renders the current state without advancing time (noise-free; depth and labels).
  RenderedStereo RenderNow();
  /// The true pose of the turntable T (centre of its top face) in W.
  Eigen::Isometry3d TrueX_WT() const;
  /// The true left-camera pose: TrueX_WB() * X_BC().
  Eigen::Isometry3d TrueX_WC() const;
  /// Not owned (null: none); when set, each Grab() adds the time of its physics
  /// ("camera/physics") and of rendering the pair with its pixel noise ("camera/render").
  /// Timing changes no image, pose or draw.
  void set_stage_times(StageTimes* times);
  /// Number of fixed physics steps taken so far.
  long long steps() const;
  const SimOptions& options() const;

  static constexpr int kLabelObject = 1;
  static constexpr int kLabelTurntable = 2;
  static constexpr int kLabelRobot = 3;
  static constexpr int kLabelGround = 4;

 private:
  BackendKind DoKind() const override { return BackendKind::kSim; }
  StereoCamera& DoCamera() override;
  MobileBase& DoBase() override;
  const Clock& DoClock() const override;
  Eigen::Isometry3d DoX_BC() const override;
  std::optional<Eigen::Isometry3d> DoTrueX_WO() const override;
  std::optional<Eigen::Isometry3d> DoTrueX_WB() const override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The factory the Agent's configuration uses: a SimBackend as a Backend.
std::unique_ptr<Backend> MakeSimBackend(const SimOptions& options);

/// The training stage of the simulator: no robot, no physics, no turntable; shows model i
/// at X_WO (on the ground plane when options.training_ground_plane) and renders from
/// exactly the requested X_WC, using the options' model set, calibration and pixel noise
/// (set pixel_noise_sigma = 0 for clean training views). Grab() stamps frames 0, 1/rate,
/// 2/rate, ... Only the model set, calibration, pixel noise, camera rate and seed are used.
std::unique_ptr<TrainingStage> MakeSimTrainingStage(const SimOptions& options);

}  // namespace nbv::sim
