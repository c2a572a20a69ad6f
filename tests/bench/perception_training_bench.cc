// Training the paper's four box models (issue 5 benchmark): wall time and database size
// with the default TrainingOptions (3 rings x 36 views per model) on the simulator's
// training stage. One iteration per repetition: a training run takes seconds.
#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include "nbv/core/training.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace nbv {
namespace {

void BM_TrainBox4(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const ModelSet set = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
  const std::string path =
      (std::filesystem::temp_directory_path() / "nbv_bench_box4.nbvdb").string();
  TrainingOptions options;
  int features = 0;
  for (auto _ : state) {
    sim::SimOptions sim;
    sim.model_set = set;
    const std::unique_ptr<TrainingStage> stage = sim::MakeSimTrainingStage(sim);
    const ModelDatabase db = TrainModelDatabase(set, *stage, options);
    db.Save(path);
    features = 0;
    for (const ModelEntry& m : db.models()) features += m.num_features();
  }
  state.counters["views"] = static_cast<double>(options.num_views() * set.models.size());
  state.counters["features"] = features;
  state.counters["db_bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_TrainBox4)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
