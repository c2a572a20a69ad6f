#include "nbv/experiments/experiment_config.h"

#include <filesystem>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "config_reader.h"
#include "nbv/experiments/model_set_yaml.h"
#include "yaml_errors.h"

namespace nbv::experiments {
namespace fs = std::filesystem;
using internal::ConfigReader;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

Vector6d Vector6(ConfigReader& r, const std::string& key, const Vector6d& fallback, double min,
                 double max) {
  const std::vector<double> v =
      r.Numbers(key, std::vector<double>(fallback.data(), fallback.data() + 6), min, max);
  return Vector6d(v.data());
}

void ReadPlanner(ConfigReader r, PlannerConfig& p) {
  p.kind = r.Choice("kind", p.kind, {"information_gain", "random", "fixed_sweep", "greedy"});
  p.compare = r.Choices("compare", p.compare, {"information_gain", "random", "fixed_sweep", "greedy"});
  p.fixed_sweep_step_rad = r.Number("fixed_sweep_step_rad", p.fixed_sweep_step_rad, 1e-3, 2 * kPi);
  p.identify_threshold = r.Number("identify_threshold", p.identify_threshold, 0.5, 1.0);
  p.settle_frames = r.Integer("settle_frames", p.settle_frames, 0, 1000);
  // Action space (Sec. IV-A: a discrete set of positions along the ring).
  p.ring.num_positions = r.Integer("candidates", 36, 1, 3600);
  p.ring.speed_mps = r.Number("speed_mps", 0.25, 0.01, 0.5);
  p.ring.cost_per_m = r.Number("action_cost_lambda", p.ring.cost_per_m, 0.0, 1e6);
  p.ring.include_current = r.Bool("include_current", p.ring.include_current);
  // F2 (Eq. 16-19).
  p.nbv.num_samples = r.Integer("monte_carlo_samples", p.nbv.num_samples, 1, 1000000);
  const std::string mode = r.Choice("mode", "fast", {"fast", "reference"});
  p.nbv.mode = mode == "fast" ? NextBestViewPlannerOptions::Mode::kFast
                              : NextBestViewPlannerOptions::Mode::kReference;
  // Pose filters (Eq. 11-13) and measurement model.
  PoseFilterOptions& f = p.tracker.filter;
  f.num_particles = r.Integer("particles", f.num_particles, 1, 10000000);
  f.motion_sigma_per_sqrt_s = Vector6(r, "motion_sigma_per_sqrt_s", f.motion_sigma_per_sqrt_s, 0.0, 10.0);
  f.init_spread = Vector6(r, "init_spread", f.init_spread, 0.0, 10.0);
  f.reinitialize_when_lost = r.Bool("reinitialize_when_lost", f.reinitialize_when_lost);
  f.regularize = r.Bool("regularize_resampling", f.regularize);
  // How much independent evidence a frame carries (EvidenceWeightOptions) and the
  // random-walk intensity estimated from the tracked motion (MotionNoiseEstimator).
  EvidenceWeightOptions& ev = p.tracker.evidence;
  ev.enabled = r.Bool("evidence_weighting", ev.enabled);
  ev.frame_position_sigma_m = r.Number("frame_position_sigma_m", ev.frame_position_sigma_m, 1e-6, 1.0);
  ev.view_correlation_angle_rad = r.Number("view_correlation_angle_rad", ev.view_correlation_angle_rad, 1e-4, kPi);
  ev.view_correlation_time_s = r.Number("view_correlation_time_s", ev.view_correlation_time_s, 1e-3, 1e6);
  p.tracker.adapt_motion_noise = r.Bool("adapt_motion_noise", p.tracker.adapt_motion_noise);
  MeasurementModelOptions& m = p.tracker.measurement;
  m.outlier_probability = r.Number("outlier_probability", m.outlier_probability, 0.0, 0.99);
  m.model_point_sigma_m = r.Number("model_point_sigma_m", m.model_point_sigma_m, 0.0, 1.0);
  m.negative_information = r.Bool("negative_information", m.negative_information);
  const std::string matcher = r.Choice("matcher", "best_bin_first", {"best_bin_first", "brute_force"});
  p.tracker.matcher.method = matcher == "best_bin_first" ? ModelMatcherOptions::Method::kBestBinFirst
                                                        : ModelMatcherOptions::Method::kBruteForce;
  p.tracker.matcher.max_checks = r.Integer("matcher_checks", p.tracker.matcher.max_checks, 1, 1000000);
  p.tracker.probability_floor = r.Number("probability_floor", p.tracker.probability_floor, 0.0, 0.1);
  r.Finish();
}

void ReadSim(ConfigReader r, sim::SimOptions& s) {
  {
    ConfigReader o = r.Sub("object");
    const Eigen::Vector3d p = o.Vector3("position", Eigen::Vector3d(s.base_position_W.x(),
                                                                    s.base_position_W.y(), 0));
    s.base_position_W = p.head<2>();
    s.base_yaw_rad = o.Number("yaw_rad", s.base_yaw_rad, -1e6, 1e6);
    s.base_height_m = o.Number("base_height_m", s.base_height_m, 0.0, 2.0);
    s.base_radius_m = o.Number("base_radius_m", s.base_radius_m, 0.01, 2.0);
    o.Finish();
  }
  {
    ConfigReader b = r.Sub("robot");
    s.robot_start_angle_rad = b.Number("start_angle_rad", s.robot_start_angle_rad, -1e6, 1e6);
    s.camera_height_m = b.Number("camera_height_m", s.camera_height_m, 0.05, 3.0);
    s.camera_pitch_down_rad = b.Number("camera_pitch_down_rad", s.camera_pitch_down_rad, -1.2, 1.2);
    s.follow_true_pose = b.Bool("follow_true_pose", s.follow_true_pose);
    s.max_wheel_speed_mps = b.Number("max_wheel_speed_mps", s.max_wheel_speed_mps, 0.01, 5.0);
    s.axle_length_m = b.Number("axle_length_m", s.axle_length_m, 0.05, 2.0);
    s.wheel_radius_m = b.Number("wheel_radius_m", s.wheel_radius_m, 0.005, 1.0);
    b.Finish();
  }
  {
    ConfigReader o = r.Sub("operator");
    sim::OperatorOptions& op = s.operator_policy;
    const std::string kind = o.Choice("policy", sim::ToString(op.kind),
                                      {"static", "random_walk", "adversarial", "scripted"});
    op.kind = sim::ParseOperatorKind(kind);
    op.walk_speed_sigma_mps = o.Number("walk_speed_sigma_mps", op.walk_speed_sigma_mps, 0, 5);
    op.walk_yaw_rate_sigma_radps = o.Number("walk_yaw_rate_sigma_radps", op.walk_yaw_rate_sigma_radps, 0, 10);
    op.change_period_s = o.Number("change_period_s", op.change_period_s, 1e-3, 1e4);
    op.max_offset_m = o.Number("max_offset_m", op.max_offset_m, 0, 10);
    op.max_turn_rate_radps = o.Number("max_turn_rate_radps", op.max_turn_rate_radps, 0, 10);
    op.dead_band_rad = o.Number("dead_band_rad", op.dead_band_rad, 0, kPi);
    op.waypoints_path = o.Path("waypoints", op.waypoints_path);
    if (op.kind == sim::OperatorKind::kScripted && op.waypoints_path.empty()) {
      o.Fail("waypoints", "the scripted operator needs a waypoints file");
    }
    o.Finish();
  }
  {
    ConfigReader o = r.Sub("odometry");
    sim::OdometryNoiseOptions& n = s.odometry;
    n.slip_mean = o.Number("slip_mean", n.slip_mean, 0, 0.5);
    n.slip_sigma = o.Number("slip_sigma", n.slip_sigma, 0, 0.5);
    n.slip_period_s = o.Number("slip_period_s", n.slip_period_s, 1e-3, 1e4);
    n.encoder_sigma_m_per_sqrt_m = o.Number("encoder_sigma_m_per_sqrt_m", n.encoder_sigma_m_per_sqrt_m, 0, 1);
    n.scale_sigma = o.Number("scale_sigma", n.scale_sigma, 0, 0.5);
    o.Finish();
  }
  s.pixel_noise_sigma = r.Number("pixel_noise_sigma", s.pixel_noise_sigma, 0, 100);
  s.physics_step_s = r.Number("physics_step_s", s.physics_step_s, 1e-4, 0.1);
  s.control_period_s = r.Number("control_period_s", s.control_period_s, 1e-3, 1.0);
  r.Finish();
}

// Training views default to the ring: distances around the ring radius, the camera's
// height above the object's bottom face (the object stands on the turntable).
void ReadTraining(ConfigReader r, ExperimentConfig& c) {
  TrainingOptions& t = c.training;
  const double R = c.ring_radius_m;
  t.distances_m = r.Numbers("distances_m", 0.2, 20.0);
  if (t.distances_m.empty()) {
    // Three rings in simulation, where the camera flies; on hardware the robot cannot
    // leave its ring.
    t.distances_m = r.Record("distances_m", c.backend == BackendKind::kHw
                                                ? std::vector<double>{R}
                                                : std::vector<double>{R - 0.15, R, R + 0.15});
  }
  t.heights_m = r.Numbers("heights_m", -3.0, 3.0);
  if (t.heights_m.empty()) {
    t.heights_m = r.Record("heights_m", std::vector<double>{c.sim.camera_height_m - c.sim.base_height_m});
  }
  t.num_azimuths = r.Integer("views", t.num_azimuths, 1, 3600);
  t.pitch_down_rad = r.Number("pitch_down_rad", c.sim.camera_pitch_down_rad, -1.5, 1.5);
  t.min_views_per_feature = r.Integer("min_views_per_feature", t.min_views_per_feature, 1, 1000);
  t.merge_distance_m = r.Number("merge_distance_m", t.merge_distance_m, 1e-4, 1.0);
  r.Finish();
  try {
    t.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail("views", e.what());
  }
}

void ReadHw(ConfigReader r, ExperimentConfig& c) {
  hw::HwBackendOptions& h = c.hw;
  hw::Er1Options& er1 = h.base.er1;
  er1.serial.path = r.String("er1_port", er1.serial.path);
  er1.serial.baud = r.Integer("er1_baud", er1.serial.baud, 1200, 4000000);
  er1.serial.toggle_dtr = r.Bool("er1_toggle_dtr", er1.serial.toggle_dtr);
  er1.metres_per_tick = r.Number("metres_per_tick", er1.metres_per_tick, 1e-9, 1e-3);
  er1.left_sign = r.Integer("left_sign", er1.left_sign, -1, 1);
  er1.right_sign = r.Integer("right_sign", er1.right_sign, -1, 1);
  er1.reply_timeout_s = r.Number("reply_timeout_s", er1.reply_timeout_s, 1e-3, 10.0);
  h.base.initial_ring_angle_rad = r.Number("start_angle_rad", h.base.initial_ring_angle_rad, -1e6, 1e6);
  h.base.follower.ring_radius_m = c.ring_radius_m;
  h.camera.calibration_path = r.Path("camera_calibration", c.calibration_path);
  h.camera.first_half_is_left = r.Bool("first_half_is_left", h.camera.first_half_is_left);
  h.camera.bayer_tile = r.Choice("bayer_tile", h.camera.bayer_tile,
                                 {"auto", "RGGB", "GBRG", "GRBG", "BGGR", "mono"});
  h.camera_height_m = r.Number("camera_height_m", h.camera_height_m, 0.05, 3.0);
  h.camera_pitch_down_rad = r.Number("camera_pitch_down_rad", h.camera_pitch_down_rad, -1.2, 1.2);
  {
    ConfigReader t = r.Sub("training");
    auto& ht = c.hw_training;
    ht.object_height_m = t.Number("object_height_m", ht.object_height_m, 0.0, 3.0);
    ht.speed_mps = t.Number("speed_mps", ht.speed_mps, 0.01, 0.5);
    ht.settle_frames = t.Integer("settle_frames", ht.settle_frames, 0, 1000);
    t.Finish();
  }
  r.Finish();
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  YAML::Node root = internal::LoadYamlFile(path);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const std::string& o : overrides) internal::ApplyOverride(root, o);

  ExperimentConfig c;
  c.source_path = fs::absolute(path).lexically_normal().string();
  ConfigReader r(c.source_path, root);

  const std::string models_path = r.Path("models");
  try {
    c.model_set = LoadModelSet(models_path);
  } catch (const std::runtime_error& e) {
    r.Fail("models", e.what());
  }
  c.database_path = r.Path("database", fs::path(models_path).replace_extension(".nbvdb").string());
  c.seed = r.Seed("seed", c.seed);
  c.duration_s = r.Number("duration_s", c.duration_s, 0.1, 1e6);
  const std::string backend = r.Choice("backend", "sim", {"sim", "hw", "replay"});
  c.backend = ParseBackendKind(backend);
  {
    ConfigReader cam = r.Sub("camera");
    c.calibration_path = cam.Path("calibration", sim::DefaultCalibrationPath());
    c.camera_rate_hz = cam.Number("rate_hz", c.camera_rate_hz, 0.1, 200.0);
    cam.Finish();
    try {
      c.calibration = LoadStereoCalibration(c.calibration_path);
    } catch (const std::runtime_error& e) {
      r.Fail("camera", std::string("calibration: ") + e.what());
    }
  }
  {
    ConfigReader ring = r.Sub("ring");
    c.ring_radius_m = ring.Number("radius_m", c.ring_radius_m, 0.2, 20.0);
    ring.Finish();
  }
  ReadPlanner(r.Sub("planner"), c.planner);
  // The model shown in simulation, by name.
  const std::string true_model = r.String("true_model", "");
  if (!true_model.empty()) {
    for (size_t i = 0; i < c.model_set.models.size(); ++i) {
      if (c.model_set.models[i].name == true_model) c.true_model = static_cast<int>(i);
    }
    if (c.true_model < 0) {
      std::string names;
      for (const auto& m : c.model_set.models) names += (names.empty() ? "" : ", ") + m.name;
      r.Fail("true_model", "'" + true_model + "' is not a model of " + models_path +
                               " (models: " + names + ")");
    }
  }
  // Backend sections: each read only by its backend, but checked for typos always.
  c.sim.model_set = c.model_set;
  c.sim.true_model_index = std::max(c.true_model, 0);
  c.sim.seed = c.seed;
  c.sim.ring_radius_m = c.ring_radius_m;
  c.sim.calibration = c.calibration;
  c.sim.calibration_path = c.calibration_path;
  c.sim.camera_rate_hz = c.camera_rate_hz;
  ReadSim(r.Sub("sim"), c.sim);
  ReadTraining(r.Sub("training"), c);
  ReadHw(r.Sub("hw"), c);
  {
    ConfigReader rep = r.Sub("replay");
    c.replay_dir = rep.Path("dir", "");
    rep.Finish();
  }
  r.Finish();

  c.planner.nbv.seed = c.seed;
  c.planner.tracker.seed = c.seed;
  c.planner.ring.ring_radius_m = c.ring_radius_m;
  c.planner.ring.X_BC = c.sim.X_BC();  // the backend's own mount replaces it at run time
  try {
    c.planner.ring.Validate();
    c.planner.nbv.Validate();
    c.planner.tracker.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail("planner", e.what());
  }
  if (c.backend == BackendKind::kSim) {
    if (c.true_model < 0) r.Fail("true_model", "simulation needs the name of the model to show");
    try {
      c.sim.Validate();
    } catch (const std::invalid_argument& e) {
      r.Fail("sim", e.what());
    }
  }
  if (c.backend == BackendKind::kHw) {
    try {
      c.hw.Validate();
    } catch (const std::invalid_argument& e) {
      r.Fail("hw", e.what());
    }
  }
  if (c.backend == BackendKind::kReplay && c.replay_dir.empty()) {
    r.Fail("replay", "the replay backend needs replay.dir (a recording made with --record)");
  }
  YAML::Emitter out;
  out << r.resolved();
  c.resolved_yaml = std::string("# resolved from ") + c.source_path + "\n" + out.c_str() + "\n";
  return c;
}

}  // namespace nbv::experiments
