#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/experiments/sweep.h"

namespace nbv::cli {
namespace {

std::string SelfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("sweep: cannot find the nbv executable (/proc/self/exe)");
  return p.string();
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "sweep", "Seeded trials for every model as the true one and every planner listed");
  auto config = std::make_shared<std::string>();
  auto trials = std::make_shared<int>(5);
  auto jobs = std::make_shared<int>(1);
  auto shard = std::make_shared<std::string>("1/1");
  auto out = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  auto no_figures = std::make_shared<bool>(false);
  auto keep_frames = std::make_shared<bool>(false);
  sub->add_option("config", *config, "experiment config (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--trials", *trials, "seeded trials per model and planner")->check(CLI::Range(1, 100000));
  sub->add_option("--jobs", *jobs, "trials run at once (processes)")->check(CLI::Range(1, 1024));
  sub->add_option("--shard", *shard, "run only shard K of N (K/N), e.g. a cluster array index");
  sub->add_option("--out", *out, "sweep directory (default runs/<config>-sweep)");
  sub->add_option("--set", *overrides, "override a config key in every trial (repeatable)");
  sub->add_flag("--no-figures", *no_figures, "do not draw Fig. 4");
  sub->add_flag("--keep-frames", *keep_frames,
                "trials keep left images and features for `nbv view` (default off)");
  sub->callback([=, &status] {
    const experiments::ExperimentConfig c = experiments::LoadExperimentConfig(*config, *overrides);
    std::vector<std::string> models;
    for (const auto& m : c.model_set.models) models.push_back(m.name);
    experiments::SweepOptions o;
    o.config_path = c.source_path;
    o.out_dir = out->empty()
                    ? "runs/" + std::filesystem::path(c.source_path).stem().string() + "-sweep"
                    : *out;
    o.nbv_executable = SelfExecutable();
    o.overrides = *overrides;
    o.trials_per_model = *trials;
    o.jobs = *jobs;
    o.shard = experiments::ParseShard(*shard);
    o.keep_frames = *keep_frames;
    // Train once before the trials start, so parallel trials do not all train at once.
    experiments::PrepareDatabase(c, true);
    const auto plan = experiments::PlanTrials(models, c.planner.compare, *trials, c.seed);
    const experiments::SweepResult r = experiments::RunSweep(o, plan);
    std::cout << "nbv sweep: " << r.planned << " trials in this shard, " << r.skipped
              << " already finished, " << r.launched << " run, " << r.failed << " failed\n"
              << "  summary: " << o.out_dir << "/summary.csv, " << o.out_dir << "/summary.md\n";
    std::cout << experiments::WriteSweepSummary(o.out_dir);
    if (!*no_figures) {
      for (const std::string& f : experiments::DrawFigures("sweep", o.out_dir)) {
        std::cout << "  figure:  " << f << "\n";
      }
    }
    status = r.failed == 0 ? 0 : 1;
  });
}

}  // namespace nbv::cli
