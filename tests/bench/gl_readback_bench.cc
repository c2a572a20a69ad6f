// Cost of the floor under every rendered frame: clear + glFinish + read back + flip to BGR.
#include <GL/gl.h>

#include <benchmark/benchmark.h>

#include "gl_context.h"

namespace {

void BM_GlClearAndReadBgr(benchmark::State& state) {
  nbv::sim::internal::GlContext context(static_cast<int>(state.range(0)),
                                        static_cast<int>(state.range(1)));
  for (auto _ : state) {
    glClearColor(0.2f, 0.3f, 0.4f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    benchmark::DoNotOptimize(context.ReadBgr().data);
  }
}
BENCHMARK(BM_GlClearAndReadBgr)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
