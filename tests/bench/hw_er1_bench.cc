// ER-1 driver round trips against the pty emulator: what one control step costs.
#include <benchmark/benchmark.h>

#include "nbv/hw/er1_driver.h"
#include "nbv/hw/er1_emulator.h"

namespace nbv::hw {
namespace {

void BM_GetCmdPosRoundTrip(benchmark::State& state) {
  Er1Emulator emulator;
  Er1Options o;
  o.serial.path = emulator.port_path();
  Er1Driver driver(o);
  driver.Initialize();
  for (auto _ : state) benchmark::DoNotOptimize(driver.Transact({0, Er1Opcode::kGetCmdPos, 0}));
}
BENCHMARK(BM_GetCmdPosRoundTrip)->Unit(benchmark::kMicrosecond);

// One Er1Base control step: encoders read twice (4 exchanges) + a velocity command (14).
void BM_ControlStep(benchmark::State& state) {
  Er1Emulator emulator;
  Er1Options o;
  o.serial.path = emulator.port_path();
  Er1Driver driver(o);
  driver.Initialize();
  double v = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(driver.ReadTicks());
    driver.SetWheelSpeeds(v, v + 0.01);
    v = v > 0.3 ? 0.1 : v + 0.001;
  }
  driver.Stop();
}
BENCHMARK(BM_ControlStep)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nbv::hw

BENCHMARK_MAIN();
