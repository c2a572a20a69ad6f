// nbv render CONFIG --out DIR [--frames N] [--set k=v]... [--drive-to RAD --speed MPS]:
// runs the simulated scene of the experiment config CONFIG (the file `nbv run`, `train`
// and `sweep` read: the model set, true_model, seed, camera, ring and `sim:` section) and
// writes, per frame, the left/right PNGs (with pixel noise, as the agent sees them), the
// true depth and segmentation of the left view, and the true poses. The scene is always
// simulated, whatever the config's backend. --drive-to makes the robot drive along the
// ring to that angle while the frames are taken.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "../src/yaml_errors.h"
#include "commands.h"
#include "nbv/core/ring_follower.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/sim/sim_backend.h"

namespace nbv::cli {
namespace {
namespace fs = std::filesystem;
namespace y = nbv::experiments::internal;

struct RenderRequest {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
  int frames = 1;
  std::optional<double> drive_to_rad;  ///< ring angle to drive to while rendering
  double speed_mps = 0.3;
};

// Before the experiment config, nbv render read a `sim:` section of its own (sim.model_set,
// sim.true_model, ..., render.action). Such a file gets an error saying what to write now,
// instead of "missing required key 'models'".
void RefuseOldRenderConfig(const std::string& path) {
  const YAML::Node root = y::LoadYamlFile(path);
  if (!root.IsMap()) return;
  const char* now =
      "nbv render now reads an experiment config, the file nbv run reads (e.g. "
      "experiments/configs/paper_box4.yaml): write 'models: SET.yaml' and 'true_model: NAME' "
      "at the top level, the scene under sim.object / sim.robot / sim.operator / "
      "sim.odometry, the ring under ring.radius_m and the camera under camera.calibration / "
      "camera.rate_hz; instead of render.action use --drive-to RAD --speed MPS";
  const YAML::Node sim = root["sim"];
  if (sim && sim.IsMap() && sim["model_set"]) {
    y::Fail(path, sim["model_set"], std::string("'sim.model_set' is an old render config: ") + now);
  }
  if (root["render"]) {
    y::Fail(path, root["render"], std::string("'render:' is an old render config: ") + now);
  }
}

experiments::ExperimentConfig LoadSceneConfig(const RenderRequest& request) {
  RefuseOldRenderConfig(request.config_path);
  std::vector<std::string> overrides = request.overrides;
  overrides.push_back("backend=sim");  // render always simulates: sim: is checked in full
  return experiments::LoadExperimentConfig(request.config_path, overrides);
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

int RunRender(const RenderRequest& request) {
  const experiments::ExperimentConfig config = LoadSceneConfig(request);
  const std::string& config_path = request.config_path;
  const std::string& out_dir = request.out_dir;
  const int frames = request.frames;
  sim::SimBackend backend(config.sim);
  if (request.drive_to_rad) {
    backend.base().Execute(MakeRingAction(backend.base().GetOdometry().ring_angle_rad,
                                          *request.drive_to_rad, request.speed_mps,
                                          config.ring_radius_m));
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
  auto request = std::make_shared<RenderRequest>();
  auto drive_to = std::make_shared<double>(0.0);
  sub->add_option("config", request->config_path,
                  "experiment config (YAML), as for nbv run")->required();
  sub->add_option("--out", request->out_dir, "output directory")->required();
  sub->add_option("--frames", request->frames,
                  "number of frames (each 1 / camera.rate_hz s apart)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--set", request->overrides,
                  "override a config key: dotted.key=value (repeatable)");
  CLI::Option* drive = sub->add_option(
      "--drive-to", *drive_to, "drive along the ring to this angle (rad) while rendering");
  sub->add_option("--speed", request->speed_mps, "speed of that drive (m/s)")
      ->check(CLI::Range(0.01, 5.0));
  sub->callback([request, drive_to, drive, &status] {
    try {
      if (drive->count() > 0) request->drive_to_rad = *drive_to;
      status = RunRender(*request);
    } catch (const std::exception& e) {
      std::cerr << "nbv render: error: " << e.what() << "\n";
      status = 1;
    }
  });
}

}  // namespace nbv::cli
