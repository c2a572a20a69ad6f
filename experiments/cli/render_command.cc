// nbv render CONFIG --out DIR [--frames N]: runs the simulated scene of CONFIG's `sim:`
// section and writes, per frame, the left/right PNGs (with pixel noise, as the agent sees
// them), the true depth and segmentation of the left view, and the true poses.
//
// CONFIG (YAML; other top-level sections are ignored). Its `sim:` schema is this command's
// own, not the experiment config's (`nbv run`), so an experiment config is refused
// (missing 'sim.model_set'); reading both with one loader is left open (issue #6 notes):
//
//   sim:
//     model_set: ../assets/models/box4/models.yaml   # relative to CONFIG, required
//     true_model: box2            # name or index (default 0)
//     seed: 1
//     ring_radius: 1.0            # m
//     robot_start_angle: 0.0      # rad
//     calibration: path.yaml      # default: BumbleBee2 320x240
//     camera_height: 0.32         # m
//     camera_pitch_down: 0.0      # rad
//     camera_rate: 15             # Hz
//     pixel_noise_sigma: 2.0
//     physics_step: 0.0041667     # s
//     control_period: 0.05        # s
//     follow_true_pose: false
//     object_yaw: 0.0             # yaw of O on the turntable (rad)
//     base: {position: [0, 0], yaw: 0, height: 0.10, radius: 0.25}
//     odometry: {slip_mean: 0.01, slip_sigma: 0.005, slip_period: 0.5,
//                encoder_sigma: 0.002, scale_sigma: 0.002}
//     operator: {policy: adversarial, max_turn_rate: 0.2, dead_band: 0.05,
//                walk_speed_sigma: 0.02, walk_yaw_rate_sigma: 0.1, change_period: 1.0,
//                max_offset: 0.15, position_walk: false, waypoints: path.txt}
//   render:                       # optional
//     action: {target_angle: 1.0, speed: 0.3}   # the robot drives while frames are taken
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "../src/yaml_errors.h"
#include "commands.h"
#include "nbv/core/ring_follower.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace nbv::cli {
namespace {
namespace fs = std::filesystem;
namespace y = nbv::experiments::internal;

template <typename T>
void Optional(const std::string& path, const YAML::Node& map, const std::string& where,
              const char* key, T* value) {
  if (map[key]) *value = y::Get<T>(path, map, where, key);
}

fs::path Relative(const fs::path& config, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : (config.parent_path() / p).lexically_normal();
}

struct RenderConfig {
  sim::SimOptions sim;
  bool drive = false;
  double target_angle_rad = 0.0;
  double speed_mps = 0.0;
};

RenderConfig LoadRenderConfig(const std::string& path) {
  const YAML::Node root = y::LoadYamlFile(path);
  const fs::path config = fs::absolute(path);
  if (!root.IsMap() || !root["sim"]) y::Fail(path, root, "missing section 'sim'");
  const YAML::Node s = root["sim"];
  y::RequireKeys(path, s, "sim", {"model_set"},
                 {"model_set", "true_model", "seed", "ring_radius", "robot_start_angle",
                  "calibration", "camera_height", "camera_pitch_down", "camera_rate",
                  "pixel_noise_sigma", "physics_step", "control_period", "follow_true_pose",
                  "object_yaw", "base", "odometry", "operator"});
  RenderConfig out;
  sim::SimOptions& o = out.sim;
  o.model_set = experiments::LoadModelSet(
      Relative(config, y::Get<std::string>(path, s, "sim", "model_set")).string());
  if (s["true_model"]) {
    const std::string name = y::Get<std::string>(path, s, "sim", "true_model");
    bool found = false;
    for (size_t i = 0; i < o.model_set.models.size(); ++i) {
      if (o.model_set.models[i].name == name || std::to_string(i) == name) {
        o.true_model_index = static_cast<int>(i);
        found = true;
      }
    }
    if (!found) {
      y::Fail(path, s["true_model"], "sim.true_model '" + name +
                                         "' is neither a model name nor an index of the set");
    }
  }
  if (s["seed"]) {
    const int seed = y::Get<int>(path, s, "sim", "seed");
    if (seed < 0) y::Fail(path, s["seed"], "sim.seed must be >= 0");
    o.seed = static_cast<std::uint64_t>(seed);
  }
  Optional(path, s, "sim", "ring_radius", &o.ring_radius_m);
  Optional(path, s, "sim", "robot_start_angle", &o.robot_start_angle_rad);
  if (s["calibration"]) {
    o.calibration_path =
        Relative(config, y::Get<std::string>(path, s, "sim", "calibration")).string();
  }
  Optional(path, s, "sim", "camera_height", &o.camera_height_m);
  Optional(path, s, "sim", "camera_pitch_down", &o.camera_pitch_down_rad);
  Optional(path, s, "sim", "camera_rate", &o.camera_rate_hz);
  Optional(path, s, "sim", "pixel_noise_sigma", &o.pixel_noise_sigma);
  Optional(path, s, "sim", "physics_step", &o.physics_step_s);
  Optional(path, s, "sim", "control_period", &o.control_period_s);
  Optional(path, s, "sim", "follow_true_pose", &o.follow_true_pose);
  if (s["object_yaw"]) {
    const double yaw = y::Get<double>(path, s, "sim", "object_yaw");
    o.X_TO = Eigen::Isometry3d(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
  if (const YAML::Node b = s["base"]) {
    y::RequireKeys(path, b, "sim.base", {}, {"position", "yaw", "height", "radius"});
    if (b["position"]) {
      if (!b["position"].IsSequence() || b["position"].size() != 2) {
        y::Fail(path, b["position"], "sim.base.position must be a list of 2 numbers [x, y]");
      }
      for (int k = 0; k < 2; ++k) {
        try {
          o.base_position_W[k] = b["position"][k].as<double>();
        } catch (const YAML::Exception&) {
          y::Fail(path, b["position"][k], "sim.base.position[" + std::to_string(k) +
                                              "] must be a number");
        }
      }
    }
    Optional(path, b, "sim.base", "yaw", &o.base_yaw_rad);
    Optional(path, b, "sim.base", "height", &o.base_height_m);
    Optional(path, b, "sim.base", "radius", &o.base_radius_m);
  }
  if (const YAML::Node d = s["odometry"]) {
    y::RequireKeys(path, d, "sim.odometry", {},
                   {"slip_mean", "slip_sigma", "slip_period", "encoder_sigma", "scale_sigma"});
    Optional(path, d, "sim.odometry", "slip_mean", &o.odometry.slip_mean);
    Optional(path, d, "sim.odometry", "slip_sigma", &o.odometry.slip_sigma);
    Optional(path, d, "sim.odometry", "slip_period", &o.odometry.slip_period_s);
    Optional(path, d, "sim.odometry", "encoder_sigma", &o.odometry.encoder_sigma_m_per_sqrt_m);
    Optional(path, d, "sim.odometry", "scale_sigma", &o.odometry.scale_sigma);
  }
  if (const YAML::Node p = s["operator"]) {
    y::RequireKeys(path, p, "sim.operator", {},
                   {"policy", "walk_speed_sigma", "walk_yaw_rate_sigma", "change_period",
                    "max_offset", "max_turn_rate", "dead_band", "position_walk", "waypoints"});
    sim::OperatorOptions& op = o.operator_policy;
    if (p["policy"]) {
      try {
        op.kind = sim::ParseOperatorKind(y::Get<std::string>(path, p, "sim.operator", "policy"));
      } catch (const std::invalid_argument& e) {
        y::Fail(path, p["policy"], std::string("sim.operator.policy: ") + e.what());
      }
    }
    Optional(path, p, "sim.operator", "walk_speed_sigma", &op.walk_speed_sigma_mps);
    Optional(path, p, "sim.operator", "walk_yaw_rate_sigma", &op.walk_yaw_rate_sigma_radps);
    Optional(path, p, "sim.operator", "change_period", &op.change_period_s);
    Optional(path, p, "sim.operator", "max_offset", &op.max_offset_m);
    Optional(path, p, "sim.operator", "max_turn_rate", &op.max_turn_rate_radps);
    Optional(path, p, "sim.operator", "dead_band", &op.dead_band_rad);
    Optional(path, p, "sim.operator", "position_walk", &op.adversarial_position_walk);
    if (p["waypoints"]) {
      op.waypoints_path =
          Relative(config, y::Get<std::string>(path, p, "sim.operator", "waypoints")).string();
    }
  }
  if (const YAML::Node r = root["render"]) {
    y::RequireKeys(path, r, "render", {}, {"action"});
    if (const YAML::Node a = r["action"]) {
      y::RequireKeys(path, a, "render.action", {"target_angle", "speed"},
                     {"target_angle", "speed"});
      out.drive = true;
      out.target_angle_rad = y::Get<double>(path, a, "render.action", "target_angle");
      out.speed_mps = y::Get<double>(path, a, "render.action", "speed");
    }
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return out;
}

std::string PoseColumns(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  std::ostringstream os;
  os << std::setprecision(9) << X.translation().x() << "," << X.translation().y() << ","
     << X.translation().z() << "," << q.w() << "," << q.x() << "," << q.y() << "," << q.z();
  return os.str();
}

void Write(const fs::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) {
    throw std::runtime_error("cannot write '" + file.string() + "'");
  }
}

int RunRender(const std::string& config_path, const std::string& out_dir, int frames) {
  const RenderConfig config = LoadRenderConfig(config_path);
  sim::SimBackend backend(config.sim);
  if (config.drive) {
    backend.base().Execute(MakeRingAction(backend.base().GetOdometry().ring_angle_rad,
                                          config.target_angle_rad, config.speed_mps,
                                          config.sim.ring_radius_m));
  }
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + out_dir + "': " + ec.message());
  std::ofstream poses(out / "poses.csv");
  if (!poses) throw std::runtime_error("cannot write '" + (out / "poses.csv").string() + "'");
  poses << "frame,stamp_s,"
           "O_x,O_y,O_z,O_qw,O_qx,O_qy,O_qz,"
           "B_x,B_y,B_z,B_qw,B_qx,B_qy,B_qz,"
           "C_x,C_y,C_z,C_qw,C_qx,C_qy,C_qz,"
           "odometry_ring_angle_rad\n";
  for (int i = 0; i < frames; ++i) {
    const StereoFrame frame = backend.camera().Grab();
    const sim::RenderedStereo& truth = backend.last_render();
    char name[32];
    std::snprintf(name, sizeof(name), "%04d", i);
    Write(out / ("left_" + std::string(name) + ".png"), frame.left);
    Write(out / ("right_" + std::string(name) + ".png"), frame.right);
    // Depth as 16-bit PNG in millimetres (0 where nothing was drawn).
    cv::Mat depth_mm(truth.depth.size(), CV_16U);
    for (int v = 0; v < truth.depth.rows; ++v) {
      for (int u = 0; u < truth.depth.cols; ++u) {
        const float z = truth.depth.at<float>(v, u);
        depth_mm.at<unsigned short>(v, u) =
            std::isfinite(z) ? cv::saturate_cast<unsigned short>(z * 1000.0f) : 0;
      }
    }
    Write(out / ("depth_mm_" + std::string(name) + ".png"), depth_mm);
    Write(out / ("labels_" + std::string(name) + ".png"), truth.labels);
    poses << i << "," << std::setprecision(9) << frame.stamp_s << ","
          << PoseColumns(*backend.TrueX_WO()) << "," << PoseColumns(*backend.TrueX_WB()) << ","
          << PoseColumns(backend.TrueX_WC()) << "," << backend.base().GetOdometry().ring_angle_rad
          << "\n";
  }
  std::ofstream readme(out / "README.txt");
  readme << "nbv render " << config_path << ": " << frames << " frames\n"
         << "left_NNNN.png / right_NNNN.png: rectified BGR stereo pair as the agent sees it "
            "(with pixel noise sigma " << config.sim.pixel_noise_sigma << ")\n"
         << "depth_mm_NNNN.png: 16-bit depth of the left view along the optical axis, mm "
            "(0 = nothing)\n"
         << "labels_NNNN.png: segmentation of the left view: 0 nothing, 1 object, 2 turntable, "
            "3 robot, 4 ground\n"
         << "poses.csv: true X_WO, X_WB, X_WC (translation m, quaternion wxyz) and the "
            "odometry ring angle per frame\n";
  std::cout << "nbv render: wrote " << frames << " frames of model '"
            << config.sim.model_set.models[config.sim.true_model_index].name << "' to "
            << out_dir << "\n";
  return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "render", "Render a simulated scene's stereo frames, depth, labels and true poses");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto frames = std::make_shared<int>(1);
  sub->add_option("config", *config, "YAML config with a 'sim:' section")->required();
  sub->add_option("--out", *out, "output directory")->required();
  sub->add_option("--frames", *frames, "number of frames (each 1 / camera_rate s apart)")
      ->check(CLI::Range(1, 100000));
  sub->callback([config, out, frames, &status] {
    try {
      status = RunRender(*config, *out, *frames);
    } catch (const std::exception& e) {
      std::cerr << "nbv render: error: " << e.what() << "\n";
      status = 1;
    }
  });
}

}  // namespace nbv::cli
