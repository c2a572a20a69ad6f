#include "nbv/experiments/experiment_config.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "config_reader.h"
#include "nbv/experiments/model_set_yaml.h"
#include "yaml_errors.h"
#include "yaml_read_archive.h"

namespace nbv::experiments {
namespace fs = std::filesystem;
using internal::ConfigReader;
using internal::YamlReadArchive;

namespace {

// The file as a YAML tree, each --set applied.
YAML::Node ParseWithOverrides(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = internal::LoadYamlFile(path);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // A file that is not a map of keys fails here, naming the file, before a --set would
  // index into it (found by fuzzing: yaml-cpp's raw "operator[] call on a scalar").
  (void)ConfigReader(path, root);
  for (const std::string& o : overrides) internal::ApplyOverride(root, o);
  return root;
}

// models: and database: (default: the model set's file with the extension .nbvdb).
void ReadModels(ConfigReader& r, ExperimentConfig& c) {
  const std::string models_path = r.Path("models");
  try {
    c.model_set = LoadModelSet(models_path);
  } catch (const std::runtime_error& e) {
    r.Fail("models", e.what());
  }
  c.database_path = r.Path("database", fs::path(models_path).replace_extension(".nbvdb").string());
}

// seed:, duration_s:, stop:, backend:, camera: (and its calibration file) and ring:.
void ReadRun(ConfigReader& r, ExperimentConfig& c) {
  YamlReadArchive a(&r);
  a.Visit(MakeNameValue("seed", &c.seed));
  a.Visit(MakeNameValue("duration_s", &c.duration_s), Bounds{0.1, 1e6});
  a.Visit(MakeNameValue("stop", &c.stop));
  a.Visit(MakeNameValue("backend", &c.backend),
          EnumNames<BackendKind>{{{"sim", BackendKind::kSim},
                                  {"hw", BackendKind::kHw},
                                  {"replay", BackendKind::kReplay}}});
  c.calibration_path = sim::DefaultCalibrationPath();
  a.Section("camera", [&c](auto* cam) {
    cam->Visit(MakeNameValue("calibration", &c.calibration_path), IsPath{});
    cam->Visit(MakeNameValue("rate_hz", &c.camera_rate_hz), Bounds{0.1, 200.0});
  });
  try {
    c.calibration = LoadStereoCalibration(c.calibration_path);
  } catch (const std::runtime_error& e) {
    r.Fail("camera", std::string("calibration: ") + e.what());
  }
  a.Section("ring", [&c](auto* ring) {
    ring->Visit(MakeNameValue("radius_m", &c.ring_radius_m), Bounds{0.2, 20.0});
  });
}

// true_model: the model shown in simulation, by name.
void ReadTrueModel(ConfigReader& r, ExperimentConfig& c) {
  const std::string true_model = r.String("true_model", "");
  if (true_model.empty()) return;
  std::string names;
  for (size_t i = 0; i < c.model_set.models.size(); ++i) {
    if (c.model_set.models[i].name == true_model) c.true_model = static_cast<int>(i);
    names += (names.empty() ? "" : ", ") + c.model_set.models[i].name;
  }
  if (c.true_model < 0) {
    r.Fail("true_model", "'" + true_model + "' is not a model of " + c.model_set.source_path +
                             " (models: " + names + ")");
  }
}

// training: — the views default to the ring: distances around the ring radius, the
// camera's height above the object's bottom face (the object stands on the turntable).
void ReadTraining(ConfigReader& r, ExperimentConfig& c) {
  TrainingOptions& t = c.training;
  const double R = c.ring_radius_m;
  // Three rings in simulation, where the camera flies; on hardware the robot cannot leave
  // its ring.
  t.distances_m = c.backend == BackendKind::kHw ? std::vector<double>{R}
                                                : std::vector<double>{R - 0.15, R, R + 0.15};
  t.heights_m = {c.sim.camera_height_m - c.sim.base_height_m};
  t.pitch_down_rad = c.sim.camera_pitch_down_rad;
  YamlReadArchive::Read(r.Sub("training"), &t);
  try {
    t.Validate();  // the checks across fields, and features: / view_table_grid: ranges
  } catch (const std::invalid_argument& e) {
    r.Fail("training", e.what());
  }
}

// hw: — the robot and camera (HwBackendOptions) and hw.training (HwTraining).
void ReadHw(ConfigReader r, ExperimentConfig& c) {
  c.hw.camera.calibration_path = c.calibration_path;  // default: the experiment's camera
  YamlReadArchive a(&r);
  c.hw.Serialize(&a);
  a.Visit(MakeNameValue("training", &c.hw_training));
  r.Finish();
}

// The experiment's own values (model set, true model, seed, ring, camera), copied into
// each option struct that needs them: the one place each is copied.
void ShareExperimentValues(ExperimentConfig& c) {
  c.sim.model_set = c.model_set;
  c.sim.true_model_index = std::max(c.true_model, 0);
  c.sim.seed = c.seed;
  c.sim.ring_radius_m = c.ring_radius_m;
  c.sim.calibration = c.calibration;
  c.sim.calibration_path = c.calibration_path;
  c.sim.camera_rate_hz = c.camera_rate_hz;
  c.planner.nbv.seed = c.seed;
  c.planner.tracker.seed = c.seed;
  c.planner.ring.ring_radius_m = c.ring_radius_m;
  c.planner.ring.X_BC = c.sim.X_BC();  // the backend's own mount replaces it at run time
  c.hw.base.follower.ring_radius_m = c.ring_radius_m;
  c.hw_training.stage.ring_radius_m = c.ring_radius_m;
  c.hw_training.stage.model_names.clear();
  for (const ModelSpec& m : c.model_set.models) c.hw_training.stage.model_names.push_back(m.name);
}

// The checks across fields (each struct's Validate) and what each backend needs.
void ValidateForBackend(const ConfigReader& r, const ExperimentConfig& c) {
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
}

std::string ResolvedYaml(const ConfigReader& r, const std::string& source_path) {
  YAML::Emitter out;
  out << r.resolved();
  return std::string("# resolved from ") + source_path + "\n" + out.c_str() + "\n";
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  ExperimentConfig c;
  c.source_path = fs::absolute(path).lexically_normal().string();
  ConfigReader r(c.source_path, ParseWithOverrides(path, overrides));
  ReadModels(r, c);
  ReadRun(r, c);
  YamlReadArchive::Read(r.Sub("planner"), &c.planner);
  ReadTrueModel(r, c);
  // Backend sections: each used only by its backend, but read (and checked for typos) always.
  YamlReadArchive::Read(r.Sub("sim"), &c.sim);
  ReadTraining(r, c);
  ReadHw(r.Sub("hw"), c);
  YamlReadArchive(&r).Section("replay", [&c](auto* rep) {
    rep->Visit(MakeNameValue("dir", &c.replay_dir), IsPath{});
  });
  r.Finish();
  ShareExperimentValues(c);
  ValidateForBackend(r, c);
  c.resolved_yaml = ResolvedYaml(r, c.source_path);
  return c;
}

}  // namespace nbv::experiments
