#include <csignal>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/experiments/run_profile.h"
#include "stop_signal.h"

namespace nbv::cli {
namespace {

std::string DefaultRunDir(const experiments::ExperimentConfig& c) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + std::filesystem::path(c.source_path).stem().string() + "-seed" +
         std::to_string(c.seed) + "-" + stamp;
}

}  // namespace

void AddRunCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand("run", "Run one experiment (Algorithm 1 in the loop)");
  auto config = std::make_shared<std::string>();
  auto backend = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto no_figures = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto record = std::make_shared<std::string>();
  auto keep_frames = std::make_shared<bool>(true);
  auto profile = std::make_shared<bool>(false);
  sub->add_option("config", *config, "experiment config (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--backend", *backend, "override the config's backend")
      ->check(CLI::IsMember({"sim", "hw", "replay"}));
  sub->add_option("--set", *overrides, "override a config key: dotted.key=value (repeatable)");
  sub->add_option("--out", *out, "run directory (default runs/<config>-seed<seed>-<time>)");
  sub->add_flag("--no-figures", *no_figures, "do not draw the figures");
  sub->add_flag("--quiet", *quiet, "no progress line");
  sub->add_flag("--keep-frames,!--no-keep-frames", *keep_frames,
                "keep left images and features for `nbv view` (default on)");
  sub->add_flag("--profile", *profile,
                "print where the wall time went (summary.json's profile: per stage total, "
                "calls, mean, share)");
  sub->add_option("--record", *record,
                  "record frames, odometry and commands here, for --backend replay");
  sub->callback([=, &status] {
    std::vector<std::string> sets = *overrides;
    if (!backend->empty()) sets.push_back("backend=" + *backend);
    const experiments::ExperimentConfig c = experiments::LoadExperimentConfig(*config, sets);
    experiments::RunOptions options;
    options.out_dir = out->empty() ? DefaultRunDir(c) : *out;
    options.figures = !*no_figures;
    options.progress = !*quiet;
    options.record_dir = *record;
    options.keep_frames = *keep_frames;
    StopSignal stop;
    experiments::RunOutcome o;
    try {
      o = experiments::RunExperiment(c, options, &stop.flag());
    } catch (const experiments::RunInterrupted& e) {
      std::cout << "nbv run: " << e.what() << "\n";
      status = stop.exit_status();
      return;
    }
    const auto& s = o.summary;
    std::cout << "nbv run: " << (s.interrupted ? "interrupted" : "finished") << " after "
              << s.simulated_duration_s << " s simulated (" << s.wall_time_s << " s wall), "
              << s.decisions << " decisions"
              << (s.ended_by == "identified_hold" ? ", stopped: " + s.held_model +
                                                        " held P >= the threshold"
                                                  : "")
              << "\n"
              << "  true model " << (s.true_model.empty() ? "(unknown)" : s.true_model)
              << ", identified "
              << (s.identified_model.empty() ? "none (a tie)" : s.identified_model);
    if (!s.true_model.empty()) std::cout << ", P(true) = " << s.p_true_final;
    std::cout << "\n  results: " << o.out_dir << "/summary.json\n";
    for (const std::string& f : o.figures) std::cout << "  figure:  " << f << "\n";
    if (options.keep_frames) {
      std::cout << "  viewer:  nbv view " << o.out_dir << "  (writes " << o.out_dir
                << "/view.html)\n";
    }
    if (*profile && s.profile) std::cout << "\n" << experiments::ProfileTable(*s.profile);
    status = s.interrupted ? stop.exit_status() : 0;
  });
}

}  // namespace nbv::cli
