// Where a paper trial's wall time goes (the "Throughput" issue: optimise from this table,
// not by guess): paper_box4.yaml shortened to the argument's simulated seconds, run as
// `nbv run --no-figures` runs it (frames kept for the viewer), and its RunProfile reported
// as counters: per stage <stage>_ms (mean per call) and <stage>_share (of the trial's
// wall time), parts as <stage>.<part>, plus other_share. Needs the box4 database that
// `make test` (or `nbv train experiments/configs/paper_box4.yaml`) builds; trains it
// otherwise (minutes).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

std::string CounterName(std::string stage) {
  for (char& c : stage) c = c == '/' ? '.' : c;
  return stage;
}

void BM_PaperTrialProfile(benchmark::State& state) {
  const double duration_s = static_cast<double>(state.range(0));
  const ExperimentConfig config = LoadExperimentConfig(
      std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml",
      {"duration_s=" + std::to_string(duration_s)});
  PrepareDatabase(config, false);  // trained outside the timing if missing
  const fs::path out = fs::temp_directory_path() / ("nbv_bench_profile_" + std::to_string(::getpid()));
  RunProfile profile;
  for (auto _ : state) {
    fs::remove_all(out);
    RunOptions options;
    options.out_dir = out.string();
    options.figures = false;
    options.progress = false;
    const RunOutcome outcome = RunExperiment(config, options);
    profile = *outcome.summary.profile;
  }
  fs::remove_all(out);
  for (const StageTimes::Stage& s : profile.stages.stages()) {
    state.counters[CounterName(s.name) + "_ms"] = s.mean_ms();
    state.counters[CounterName(s.name) + "_share"] = s.total_s() / profile.wall_s;
  }
  state.counters["other_share"] = 1.0 - profile.stages.TopLevelTotalS() / profile.wall_s;
  state.counters["wall_s"] = profile.wall_s;
  state.SetLabel("paper_box4, " + std::to_string(state.range(0)) + " s simulated");
}
BENCHMARK(BM_PaperTrialProfile)->Arg(40)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace nbv::experiments

BENCHMARK_MAIN();
