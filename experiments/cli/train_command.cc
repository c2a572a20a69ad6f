// nbv train: the training phase (paper Sec. IV-A) on the simulator's training stage.
//
// `nbv train CONFIG [--set k=v]... [--out DB]` trains from an experiment config (its model
// set, `training:` viewpoints and `sim:` scene) into its `database:` (or --out);
// `nbv train --models M.yaml --out DB [flags]` takes the model set and viewpoints as flags.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "nbv/core/training.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"
#include "nbv/sim/sim_options.h"

namespace nbv::cli {
namespace {

struct TrainArgs {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string models_path;
  std::string out_path;
  std::string calib_path;
  TrainingOptions options;
  double pixel_noise_sigma = 2.0;
  std::uint64_t seed = 1;
  bool quiet = false;
};

// Progress on stderr: a rewritten line on a terminal, a line per quarter otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}

  void operator()(const TrainingProgress& p) {
    if (quiet_) return;
    std::ostringstream os;
    os << "nbv train: model " << p.model + 1 << "/" << p.num_models << " '" << p.model_name
       << "': ";
    if (p.model_done) {
      os << p.num_views << " views, " << p.model_features << " features";
      std::cerr << (tty_ ? "\r\033[K" : "") << os.str() << "\n";
      return;
    }
    os << "view " << p.view << "/" << p.num_views << " (" << p.view_features
       << " features on the model)";
    if (tty_) {
      std::cerr << "\r\033[K" << os.str() << std::flush;
    } else if (p.view == 1 || (p.view * 4) / p.num_views != ((p.view - 1) * 4) / p.num_views) {
      std::cerr << os.str() << "\n";
    }
  }

 private:
  bool quiet_;
  bool tty_;
};

int RunTrain(const TrainArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  args.options.Validate();
  experiments::CheckDatabaseOutputPath(args.out_path);  // before the training, not after
  sim::SimOptions sim;
  sim.model_set = experiments::LoadModelSet(args.models_path);
  sim.pixel_noise_sigma = args.pixel_noise_sigma;
  sim.seed = args.seed;
  sim.calibration_path = args.calib_path.empty() ? sim::DefaultCalibrationPath() : args.calib_path;
  const std::unique_ptr<TrainingStage> stage = sim::MakeSimTrainingStage(sim);

  ProgressPrinter printer(args.quiet);
  std::vector<TrainingModelSummary> summary;
  const ModelDatabase db = TrainModelDatabase(
      sim.model_set, *stage, args.options,
      [&printer](const TrainingProgress& p) { printer(p); }, &summary);
  const std::filesystem::path out(args.out_path);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  db.Save(args.out_path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::cout << "model database " << args.out_path << " ("
            << std::filesystem::file_size(args.out_path) << " bytes), model set "
            << sim.model_set.source_path << " (fingerprint " << db.model_set_fingerprint()
            << ")\n";
  for (const TrainingModelSummary& s : summary) {
    std::cout << "  " << std::left << std::setw(12) << s.name << std::right << " "
              << s.merged_features << " features (" << s.shared_features
              << " shared with other models) from " << s.observations
              << " observations in " << s.views << " views (median "
              << s.median_views_per_feature << " views per feature)\n";
  }
  std::cout << "trained in " << std::fixed << std::setprecision(1) << seconds << " s\n";
  return 0;
}

}  // namespace

void AddTrainCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "train",
      "Training phase: show each model of a model set to the simulated stereo camera from "
      "many viewpoints and write the model database (features + view tables)");
  auto args = std::make_shared<TrainArgs>();
  sub->add_option("config", args->config_path,
                  "Experiment config (YAML): train its model set into its database")
      ->check(CLI::ExistingFile);
  sub->add_option("--set", args->overrides, "With CONFIG: override a key, dotted.key=value");
  auto* models = sub->add_option("--models", args->models_path,
                                 "Model-set YAML (e.g. assets/models/box4/models.yaml)");
  sub->add_option("--out", args->out_path, "Model database file to write (CONFIG: default its database)");
  sub->add_option("--calib", args->calib_path,
                  "Stereo calibration YAML (default: the BumbleBee2 at 320x240)");
  sub->add_option("--azimuths", args->options.num_azimuths, "Views round the object per ring")
      ->capture_default_str();
  sub->add_option("--distances", args->options.distances_m,
                  "Camera distances from the object's axis (m), one ring each")
      ->capture_default_str();
  sub->add_option("--heights", args->options.heights_m,
                  "Camera heights above the object's base (m), one ring each")
      ->capture_default_str();
  sub->add_option("--pitch", args->options.pitch_down_rad, "Downward camera pitch (rad)")
      ->capture_default_str();
  sub->add_option("--min-views", args->options.min_views_per_feature,
                  "Views a feature must be seen in to be kept")
      ->capture_default_str();
  sub->add_option("--pixel-noise", args->pixel_noise_sigma,
                  "Gaussian pixel noise of the rendered training images (grey levels)")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the rendering noise")->capture_default_str();
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  sub->callback([args, models, &status] {
    if (args->config_path.empty() == models->empty()) {
      throw std::runtime_error("nbv train: give either an experiment CONFIG or --models (with --out)");
    }
    if (args->config_path.empty()) {
      if (args->out_path.empty()) throw std::runtime_error("nbv train: --models needs --out DB");
      status = RunTrain(*args);
      return;
    }
    const experiments::ExperimentConfig c =
        experiments::LoadExperimentConfig(args->config_path, args->overrides);
    const std::string out = args->out_path.empty() ? c.database_path : args->out_path;
    const ModelDatabase db = experiments::TrainDatabase(c, out, !args->quiet);
    int features = 0;
    for (const ModelEntry& m : db.models()) features += m.num_features();
    std::cout << "nbv train: " << db.num_models() << " models, " << features
              << " features written to " << out << "\n";
    status = 0;
  });
}

}  // namespace nbv::cli
