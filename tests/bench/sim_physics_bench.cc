// Physics alone: a 300 s trial's world (robot driving ring actions back and forth, the
// adversarial operator turning the object) without rendering. Reports the real-time factor.
#include <benchmark/benchmark.h>

#include "nbv/core/ring_follower.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace {

void BM_Physics300sTrial(benchmark::State& state) {
  nbv::sim::SimOptions options;
  options.model_set = nbv::experiments::LoadModelSet(nbv::sim::DefaultBox4ModelSetPath());
  options.operator_policy.kind = state.range(0) == 0 ? nbv::sim::OperatorKind::kAdversarial
                                                     : nbv::sim::OperatorKind::kRandomWalk;
  const double trial_s = 300.0;
  for (auto _ : state) {
    nbv::sim::SimBackend backend(options);
    double target = 1.0;
    for (double t = 0; t < trial_s; t += 0.5) {
      if (backend.base().IsIdle()) {
        const double from = backend.base().GetOdometry().ring_angle_rad;
        backend.base().Execute(nbv::MakeRingAction(from, target, 0.3, options.ring_radius_m));
        target = -target * 1.3;
        if (std::abs(target) > 3.0) target = 0.8;
      }
      backend.Advance(0.5);
    }
    benchmark::DoNotOptimize(backend.TrueX_WB());
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      trial_s * state.iterations(), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) == 0 ? "adversarial operator" : "random-walk operator");
}
BENCHMARK(BM_Physics300sTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
