#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "nbv/core/model_set.h"
#include "nbv/core/name_value.h"
#include "nbv/core/stereo_calibration.h"

namespace nbv::sim {

/// How the operator moves the object's base (paper Sec. IV-A: "the object was moved by an
/// operator who tried to keep the discriminating face hidden").
enum class OperatorKind {
  kStatic,       ///< the base never moves
  kRandomWalk,   ///< random walk in planar position and yaw, kept inside the ring
  kAdversarial,  ///< yaws the distinguishing face away from the robot at a bounded rate
                 ///< (position fixed unless adversarial_position_walk); holds still when
                 ///< the true model has no distinguishing_normal (e.g. pairs4)
  kScripted,     ///< follows timed waypoints read from a file
};

/// "static", "random_walk", "adversarial", "scripted".
std::string ToString(OperatorKind kind);
/// Parses the names above; throws std::invalid_argument naming the value otherwise.
OperatorKind ParseOperatorKind(const std::string& text);

/// The operator's parameters. Positions are of the base's centre on the ground, in W.
struct OperatorOptions {
  OperatorKind kind = OperatorKind::kStatic;
  /// Random walk: standard deviation of the base's planar velocity and yaw rate, drawn
  /// afresh every `change_period_s` (m/s, rad/s).
  double walk_speed_sigma_mps = 0.02;
  double walk_yaw_rate_sigma_radps = 0.1;
  double change_period_s = 1.0;
  /// The base's centre stays within this distance of the ring centre (m), < ring radius.
  double max_offset_m = 0.15;
  /// Adversarial: largest yaw rate of the base (rad/s). Must stay below the robot's angular
  /// speed on the ring (max wheel speed / ring radius), so that a moving robot can win.
  double max_turn_rate_radps = 0.2;
  /// Adversarial: the operator aims the distinguishing face's normal directly away from
  /// the robot and does not turn while it is within this angle of that aim (rad).
  double dead_band_rad = 0.05;
  /// Adversarial: also random-walk the base's position (walk_speed_sigma_mps,
  /// change_period_s, max_offset_m) while turning, like the filter's motion model.
  bool adversarial_position_walk = false;
  /// Scripted: a text file with one waypoint per line `t x y yaw` (s, m, m, rad), times
  /// strictly increasing; '#' starts a comment. The base moves linearly between
  /// waypoints and holds the last one.
  std::string waypoints_path;

  /// The config's `sim.operator` section (name_value.h); its bounds are the ranges
  /// Validate checks.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MakeNameValue("policy", &kind),
             EnumNames<OperatorKind>{{{"static", OperatorKind::kStatic},
                                      {"random_walk", OperatorKind::kRandomWalk},
                                      {"adversarial", OperatorKind::kAdversarial},
                                      {"scripted", OperatorKind::kScripted}}});
    a->Visit(NBV_NVP(walk_speed_sigma_mps), Bounds{0.0, 5.0});
    a->Visit(NBV_NVP(walk_yaw_rate_sigma_radps), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(change_period_s), Bounds{1e-3, 1e4});
    a->Visit(NBV_NVP(max_offset_m), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(max_turn_rate_radps), Bounds{1e-6, 10.0});
    a->Visit(NBV_NVP(dead_band_rad), Bounds{0.0, 3.14159265358979323846});
    a->Visit(NBV_NVP(adversarial_position_walk));
    a->Visit(MakeNameValue("waypoints", &waypoints_path), IsPath{});
  }

  /// Throws std::invalid_argument naming the field and value (`ring_radius_m` and the
  /// robot's angular speed bound the offset and the adversarial turn rate).
  void Validate(double ring_radius_m, double robot_max_angular_speed_radps) const;
};

/// Wheel odometry error model of the simulated ER-1. The wheels slip on the ground: each
/// wheel moves the ground by (1 - slip) times what its motor turned, slip drawn per wheel
/// every `slip_period_s` from N(slip_mean, slip_sigma) clipped to [0, 0.5]. The encoders
/// count the motor's turn, with zero-mean Gaussian noise of variance
/// `encoder_sigma_m_per_sqrt_m`^2 per metre travelled, and a fixed per-wheel scale error
/// drawn once from N(0, scale_sigma). All zero = perfect odometry.
struct OdometryNoiseOptions {
  double slip_mean = 0.01;
  double slip_sigma = 0.005;
  double slip_period_s = 0.5;
  double encoder_sigma_m_per_sqrt_m = 0.002;
  double scale_sigma = 0.002;

  /// The config's `sim.odometry` section; its bounds are the ranges Validate checks.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(slip_mean), Bounds{0.0, 0.5});
    a->Visit(NBV_NVP(slip_sigma), Bounds{0.0, 0.5});
    a->Visit(NBV_NVP(slip_period_s), Bounds{1e-3, 1e4});
    a->Visit(NBV_NVP(encoder_sigma_m_per_sqrt_m), Bounds{0.0, 1.0});
    a->Visit(NBV_NVP(scale_sigma), Bounds{0.0, 0.5});
  }

  void Validate() const;  ///< throws std::invalid_argument naming the field and value
};

/// Everything that defines a simulated trial. Defaults are the paper's scenario: the four
/// box models, the BumbleBee2 at 320x240, the ER-1 on a ring of 1 m.
struct SimOptions {
  /// The known models; the shown object is `model_set.models[true_model_index]`.
  ModelSet model_set;
  int true_model_index = 0;
  /// The object's frame O relative to the top centre of its base (the turntable) — the
  /// model stands on the base; usually a yaw only.
  Eigen::Isometry3d X_TO = Eigen::Isometry3d::Identity();
  /// Initial planar pose of the base (turntable) on the ground: centre (x, y) in W and yaw.
  Eigen::Vector2d base_position_W = Eigen::Vector2d::Zero();
  double base_yaw_rad = 0.0;
  double base_height_m = 0.10;  ///< height of the turntable the object stands on (m)
  double base_radius_m = 0.25;  ///< radius of the turntable (m)

  double ring_radius_m = 1.0;   ///< R (m); the robot's base origin drives on this circle
  double robot_start_angle_rad = 0.0;  ///< initial ring angle (rad, about +z from +x)

  /// Camera calibration: `calibration` when its size is non-empty, else read from
  /// `calibration_path` (default: assets/calibration/bumblebee2_320x240.yaml).
  StereoCalibration calibration;
  std::string calibration_path;
  /// Left camera mount on the ER-1: height of its optical centre above the ground (m) and
  /// downward pitch (rad). The camera looks along the base's +y (to the robot's left),
  /// i.e. at the ring centre when the robot drives counter-clockwise along the ring;
  /// optical x = base x. X_BC() computes the resulting transform.
  double camera_height_m = 0.32;
  double camera_pitch_down_rad = 0.0;
  double camera_rate_hz = 15.0;  ///< Grab() advances the simulation by 1 / rate (s)
  double pixel_noise_sigma = 2.0;  ///< Gaussian noise added to each 8-bit channel (0 = none)
  /// Grab() also reads back the left view's depth and labels (SimBackend::last_render());
  /// off saves about 0.3 ms per frame at 320x240 when nobody looks at the ground truth.
  bool render_ground_truth = true;
  /// MakeSimTrainingStage draws the ground plane under the model (as a real training room
  /// would have a floor); false renders the model alone on the background colour.
  bool training_ground_plane = true;

  double physics_step_s = 1.0 / 240.0;  ///< fixed Bullet step (s)
  double control_period_s = 0.05;       ///< RingFollower period (s; Player polls at 50 ms)
  /// The ring follower steers from the odometry estimate (as on hardware) when false, from
  /// the true pose when true.
  bool follow_true_pose = false;
  double max_wheel_speed_mps = 0.5;  ///< ER-1 (Player)
  double axle_length_m = 0.38;       ///< ER-1 (Player)
  double wheel_radius_m = 0.055;     ///< ER-1 (Player)
  OdometryNoiseOptions odometry;
  OperatorOptions operator_policy;
  std::uint64_t seed = 1;  ///< seeds every random draw of the trial

  /// The config's `sim:` section (name_value.h): the scene (object, robot, operator,
  /// odometry, noise, steps). Its bounds are the ranges Validate checks. The model set,
  /// true model, seed, ring, camera and calibration are the experiment's own keys
  /// (top level, `ring:`, `camera:`), shared by every backend; the experiment config
  /// copies them in (ShareExperimentValues in experiments/src/experiment_config.cc).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Section("object", [this](auto* o) {
      // [x, y, z] of the base's centre; z is the ground's (0), not read.
      Eigen::Vector3d position(base_position_W.x(), base_position_W.y(), 0.0);
      o->Visit(MakeNameValue("position", &position));
      base_position_W = position.head<2>();
      o->Visit(MakeNameValue("yaw_rad", &base_yaw_rad), Bounds{-1e6, 1e6});
      o->Visit(NBV_NVP(base_height_m), Bounds{1e-3, 2.0});
      o->Visit(NBV_NVP(base_radius_m), Bounds{0.01, 2.0});
    });
    a->Section("robot", [this](auto* r) {
      r->Visit(MakeNameValue("start_angle_rad", &robot_start_angle_rad), Bounds{-1e6, 1e6});
      r->Visit(NBV_NVP(camera_height_m), Bounds{0.05, 3.0});
      r->Visit(NBV_NVP(camera_pitch_down_rad), Bounds{-1.2, 1.2});
      r->Visit(NBV_NVP(follow_true_pose));
      r->Visit(NBV_NVP(max_wheel_speed_mps), Bounds{0.01, 5.0});
      r->Visit(NBV_NVP(axle_length_m), Bounds{0.05, 2.0});
      r->Visit(NBV_NVP(wheel_radius_m), Bounds{0.005, 1.0});
    });
    a->Visit(MakeNameValue("operator", &operator_policy));
    a->Visit(NBV_NVP(odometry));
    a->Visit(NBV_NVP(pixel_noise_sigma), Bounds{0.0, 100.0});
    a->Visit(NBV_NVP(physics_step_s), Bounds{1e-4, 0.02});
    a->Visit(NBV_NVP(control_period_s), Bounds{1e-3, 1.0});
  }

  /// Throws std::invalid_argument naming the bad field and value.
  void Validate() const;
  /// The calibration in use: `calibration` or the file's. Throws like LoadStereoCalibration.
  StereoCalibration ResolveCalibration() const;
  /// X_BC: the left camera's optical frame C in the base frame B.
  Eigen::Isometry3d X_BC() const;
  /// X_WO of the object at the start: base pose, lifted by base_height_m, times X_TO.
  Eigen::Isometry3d InitialX_WO() const;
};

/// The default calibration file, assets/calibration/bumblebee2_320x240.yaml of the source
/// tree the library was built from.
std::string DefaultCalibrationPath();
/// assets/models/box4/models.yaml of the source tree the library was built from.
std::string DefaultBox4ModelSetPath();

}  // namespace nbv::sim
