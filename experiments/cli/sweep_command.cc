#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "nbv/core/training.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "nbv/experiments/slurm_sweep.h"
#include "nbv/experiments/sweep.h"

namespace nbv::cli {
namespace {

std::string SelfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("sweep: cannot find the nbv executable (/proc/self/exe)");
  return p.string();
}

// Array tasks by default: one per trial, up to this many (a cluster's MaxArraySize is
// 1001 unless raised; a task's start-up is small next to a trial).
constexpr int kDefaultMaxArraySize = 100;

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
  auto no_summary = std::make_shared<bool>(false);
  auto no_train = std::make_shared<bool>(false);
  auto slurm = std::make_shared<bool>(false);
  auto collect = std::make_shared<bool>(false);
  auto partition = std::make_shared<std::string>();
  auto array_size = std::make_shared<int>(0);
  auto time_limit = std::make_shared<std::string>();
  auto job_name = std::make_shared<std::string>("nbv-sweep");
  auto sbatch_args = std::make_shared<std::vector<std::string>>();
  auto dependent_collect = std::make_shared<bool>(false);
  auto wait = std::make_shared<bool>(false);
  sub->add_option("config", *config, "experiment config (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--trials", *trials, "seeded trials per model and planner")->check(CLI::Range(1, 100000));
  CLI::Option* jobs_opt =
      sub->add_option("--jobs", *jobs, "trials run at once (processes; with --slurm: per array task)")
          ->check(CLI::Range(1, 1024));
  CLI::Option* shard_opt =
      sub->add_option("--shard", *shard, "run only shard K of N (K/N), e.g. a cluster array index");
  sub->add_option("--out", *out, "sweep directory (default runs/<config>-sweep)");
  sub->add_option("--set", *overrides, "override a config key in every trial (repeatable)");
  sub->add_flag("--no-figures", *no_figures, "do not draw Fig. 4");
  CLI::Option* keep_frames_opt = sub->add_flag(
      "--keep-frames", *keep_frames, "trials keep left images and features for `nbv view` (default off)");
  CLI::Option* no_summary_opt = sub->add_flag(
      "--no-summary", *no_summary,
      "do not write summary.csv, summary.md or Fig. 4 (the shards of a cluster array: --collect merges)");
  CLI::Option* no_train_opt = sub->add_flag(
      "--no-train", *no_train, "fail instead of training when the model database is missing or stale");
  // Slurm (slurm_sweep.h).
  CLI::Option* slurm_opt = sub->add_flag(
      "--slurm", *slurm,
      "submit the sweep to Slurm as an sbatch job array (task K runs --shard K/N) and return");
  CLI::Option* collect_opt = sub->add_flag(
      "--collect", *collect,
      "merge the trials in the sweep directory into summary.csv, summary.md and Fig. 4; "
      "names the trials missing or failed (exit 1 while any is)");
  std::vector<CLI::Option*> slurm_only = {
      sub->add_option("--partition", *partition, "--slurm: the partition (default: the cluster's)"),
      sub->add_option("--array-size", *array_size,
                      "--slurm: array tasks N, each a shard (default: one per trial, at most " +
                          std::to_string(kDefaultMaxArraySize) + ")")
          ->check(CLI::PositiveNumber),
      sub->add_option("--time", *time_limit, "--slurm: time limit per array task (sbatch --time)"),
      sub->add_option("--job-name", *job_name, "--slurm: the job name (default nbv-sweep)"),
      sub->add_option("--sbatch-arg", *sbatch_args,
                      "--slurm: another #SBATCH option for the jobs, e.g. --sbatch-arg=--account=A "
                      "(repeatable)"),
      sub->add_flag("--dependent-collect", *dependent_collect,
                    "--slurm: also submit a job that runs --collect after the array ends"),
      sub->add_flag("--wait", *wait,
                    "--slurm: wait for the jobs to leave the queue, then --collect here"),
  };
  for (CLI::Option* o : slurm_only) o->needs(slurm_opt);
  slurm_opt->excludes(collect_opt)->excludes(shard_opt)->excludes(no_summary_opt)
      ->excludes(no_train_opt);
  collect_opt->excludes(shard_opt)->excludes(jobs_opt)->excludes(keep_frames_opt)
      ->excludes(no_summary_opt)->excludes(no_train_opt);

  sub->callback([=, &status] {
    namespace fs = std::filesystem;
    const experiments::ExperimentConfig c = experiments::LoadExperimentConfig(*config, *overrides);
    std::vector<std::string> models;
    for (const auto& m : c.model_set.models) models.push_back(m.name);
    const std::string out_dir =
        out->empty() ? "runs/" + fs::path(c.source_path).stem().string() + "-sweep" : *out;
    const auto plan = experiments::PlanTrials(models, c.planner.compare, *trials, c.seed);
    // What reruns this sweep's unfinished trials here (--collect on a sweep not submitted).
    std::string rerun = experiments::ShellQuote(SelfExecutable()) + " sweep " +
                        experiments::ShellQuote(c.source_path) + " --out " +
                        experiments::ShellQuote(out_dir) + " --trials " + std::to_string(*trials);
    for (const std::string& s : *overrides) rerun += " --set " + experiments::ShellQuote(s);

    if (*collect) {
      const experiments::CollectResult r =
          experiments::CollectSweep(out_dir, plan, !*no_figures, rerun);
      std::cout << r.report;
      status = r.progress.unfinished() == 0 ? 0 : 1;
      return;
    }

    if (*no_train) {
      // A cluster array's task: the database was trained before submitting; many tasks must
      // not train the same file at once.
      const std::string stale =
          c.backend == BackendKind::kSim
              ? DatabaseStaleReason(c.database_path, c.model_set, c.training)
              : DatabaseStaleReason(c.database_path, c.model_set);
      if (!stale.empty()) {
        throw std::runtime_error("model database '" + c.database_path + "': " + stale +
                                 " (--no-train: train it once first, e.g. nbv train)");
      }
    } else {
      // Train once before the trials start (or the jobs are submitted), so parallel trials
      // do not all train at once.
      experiments::PrepareDatabase(c, true);
    }

    if (*slurm) {
      experiments::SlurmSweepOptions so;
      so.nbv_executable = SelfExecutable();
      so.config_path = fs::absolute(c.source_path).lexically_normal().string();
      so.out_dir = fs::absolute(out_dir).lexically_normal().string();
      so.overrides = *overrides;
      so.trials_per_model = *trials;
      const int planned = static_cast<int>(plan.size());
      so.array_size = *array_size > 0 ? *array_size : std::min(planned, kDefaultMaxArraySize);
      if (so.array_size > planned) {
        std::cerr << "nbv sweep: --array-size " << so.array_size << " is more than the "
                  << planned << " trials; using " << planned << "\n";
        so.array_size = planned;
      }
      so.jobs_per_task = *jobs;
      so.partition = *partition;
      so.time_limit = *time_limit;
      so.job_name = *job_name;
      so.sbatch_args = *sbatch_args;
      so.keep_frames = *keep_frames;
      so.figures = !*no_figures;
      for (const std::string& path : {so.out_dir, so.nbv_executable, so.config_path}) {
        for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/"}) {
          if (path.rfind(local, 0) == 0) {
            std::cerr << "nbv sweep: warning: " << path << " is under " << local
                      << ", which compute nodes do not share on most clusters\n";
          }
        }
      }
      const experiments::SlurmSubmission s =
          experiments::SubmitSlurmSweep(so, plan, *dependent_collect);
      std::vector<std::string> waited;
      if (s.array_job_id.empty()) {
        std::cout << "nbv sweep: all " << s.trials << " trials in " << so.out_dir
                  << " have finished; nothing to submit\n";
        if (!*wait) std::cout << "  collect:\n    " << experiments::CollectCommand(so) << "\n";
      } else {
        std::cout << "nbv sweep: submitted array job " << s.array_job_id << ": "
                  << s.tasks.size() << " task(s) of " << so.array_size << " (--array="
                  << experiments::ArraySpec(s.tasks) << ") for the "
                  << s.trials - s.finished_before << " unfinished of " << s.trials << " trials"
                  << (so.partition.empty() ? "" : " on partition ") << so.partition << "\n"
                  << "  script:  " << s.array_script << "\n"
                  << "  logs:    " << so.out_dir << "/slurm/" << s.array_job_id
                  << "_<task>.out, " << so.out_dir << "/trials/<trial>.log\n";
        waited.push_back(s.array_job_id);
        if (!s.collect_job_id.empty()) {
          std::cout << "  collect: job " << s.collect_job_id << " merges the trials after it ("
                    << so.out_dir << "/slurm/collect_" << s.collect_job_id << ".out)\n";
          waited.push_back(s.collect_job_id);
        } else if (!*wait) {
          std::cout << "  collect when it has ended:\n    " << experiments::CollectCommand(so)
                    << "\n";
        }
      }
      if (*wait) {
        experiments::WaitForJobs(waited);
        const experiments::CollectResult r =
            experiments::CollectSweep(so.out_dir, plan, !*no_figures, "");
        std::cout << r.report;
        status = r.progress.unfinished() == 0 ? 0 : 1;
      }
      return;
    }

    experiments::SweepOptions o;
    o.config_path = c.source_path;
    o.out_dir = out_dir;
    o.nbv_executable = SelfExecutable();
    o.overrides = *overrides;
    o.trials_per_model = *trials;
    o.jobs = *jobs;
    o.shard = experiments::ParseShard(*shard);
    o.keep_frames = *keep_frames;
    o.write_summary = !*no_summary;
    const experiments::SweepResult r = experiments::RunSweep(o, plan);
    std::cout << "nbv sweep: " << r.planned << " trials in this shard, " << r.skipped
              << " already finished, " << r.launched << " run, " << r.failed << " failed\n";
    if (!*no_summary) {
      std::cout << "  summary: " << o.out_dir << "/summary.csv, " << o.out_dir << "/summary.md\n"
                << experiments::WriteSweepSummary(o.out_dir);
      if (!*no_figures) {
        for (const std::string& f : experiments::DrawFigures("sweep", o.out_dir)) {
          std::cout << "  figure:  " << f << "\n";
        }
      }
    }
    status = r.failed == 0 ? 0 : 1;
  });
}

}  // namespace nbv::cli
