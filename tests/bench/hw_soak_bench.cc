// Fault to motors stopped on the ER-1 emulator: an Er1Base drives a long ring action, a
// serial fault is injected at a random moment (seeded), and the time from the injection to
// the emulator latching velocity zero on both axes is recorded, per fault:
//   drop     the last byte of a reply is lost (short reply)
//   lost     a command byte is lost (the RCM never replies)
//   corrupt  a reply's checksum byte is wrong
//   stall    the RCM stops reading and replying for 0.3 s (the stop can only land after)
//   unplug   the port hangs up and a new pty appears at the same path after 0.2 s
// Two variants in the same run: the fixed 0.6 s reply timeout (reply_timeout_floor_s =
// reply_timeout_s: main's behaviour before the adaptive timeout) and the adaptive one
// (defaults: max(30 ms, 4 x p99 round trip), bounded by 0.6 s). Counters: median, p90 and
// max of fault-to-stopped (from the injection request: includes the wait for the next
// exchange, up to a control period), wire-to-stopped (from the moment the emulator applied
// the fault to a byte: Er1Emulator::fault_applied_at) and fault-to-detected, in ms. The iteration
// time (manual) is fault-to-stopped, so Google Benchmark's mean is its mean.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <thread>
#include <vector>

#include "nbv/core/action_space.h"
#include "nbv/hw/er1_base.h"
#include "nbv/hw/er1_emulator.h"
#include "wait_for.h"

namespace nbv::hw {
namespace {

using test::WaitFor;

using std::chrono::steady_clock;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

enum Fault { kDrop, kLost, kCorrupt, kStall, kUnplug };

void Inject(Er1Emulator& e, int fault) {
  switch (fault) {
    case kDrop: e.DropReplyBytes(1); break;
    case kLost: e.DropCommandBytes(1); break;
    case kCorrupt: e.CorruptReplies(1); break;
    case kStall: e.Stall(0.3); break;
    default: e.Disconnect(0.2); break;
  }
}

// state.range(0): the fault; range(1): 1 adaptive timeout, 0 fixed 0.6 s.
void BM_FaultToStopped(benchmark::State& state) {
  const int fault = static_cast<int>(state.range(0));
  const bool adaptive = state.range(1) != 0;
  std::mt19937 rng(1234u + static_cast<unsigned>(fault));
  std::uniform_real_distribution<double> delay_s(0.0, 0.1);  // a random phase of the 50 ms loop
  std::vector<double> stopped_ms, detected_ms, wire_ms;
  int missed = 0;
  for (auto _ : state) {
    Er1Emulator emulator;
    Er1BaseOptions o;
    o.er1.serial.path = emulator.port_path();
    o.er1.reply_timeout_s = 0.6;
    if (!adaptive) o.er1.reply_timeout_floor_s = o.er1.reply_timeout_s;
    o.follower.ring_radius_m = 1.0;
    o.handle_stop_signals = false;
    Er1Base base(o);
    base.Execute(MakeRingAction(0.0, 1.5, 0.1, 1.0));
    WaitFor([&] { return !emulator.motors_stopped(); }, 2.0);
    // Let the round-trip window fill (an action's first second), then a random phase.
    std::this_thread::sleep_for(std::chrono::duration<double>(0.5 + delay_s(rng)));
    const auto injected = steady_clock::now();
    Inject(emulator, fault);
    const bool stopped =
        WaitFor([&] { return base.fault().has_value() && emulator.motors_stopped(); }, 3.0);
    if (!stopped || !emulator.stopped_at()) {
      ++missed;
      state.SetIterationTime(3.0);
      continue;
    }
    const double s = std::chrono::duration<double>(*emulator.stopped_at() - injected).count();
    const double d = std::chrono::duration<double>(base.fault()->detected - injected).count();
    stopped_ms.push_back(s * 1e3);
    detected_ms.push_back(d * 1e3);
    if (emulator.fault_applied_at()) {
      wire_ms.push_back(
          std::chrono::duration<double>(*emulator.stopped_at() - *emulator.fault_applied_at())
              .count() * 1e3);
    }
    state.SetIterationTime(s);
  }
  state.counters["stopped_median_ms"] = Quantile(stopped_ms, 0.5);
  state.counters["stopped_p90_ms"] = Quantile(stopped_ms, 0.9);
  state.counters["stopped_max_ms"] = Quantile(stopped_ms, 1.0);
  state.counters["wire_median_ms"] = Quantile(wire_ms, 0.5);
  state.counters["wire_max_ms"] = Quantile(wire_ms, 1.0);
  state.counters["detected_median_ms"] = Quantile(detected_ms, 0.5);
  state.counters["detected_max_ms"] = Quantile(detected_ms, 1.0);
  state.counters["not_stopped"] = missed;
}
BENCHMARK(BM_FaultToStopped)
    ->ArgNames({"fault", "adaptive"})
    ->ArgsProduct({{kDrop, kLost, kCorrupt, kStall, kUnplug}, {0, 1}})
    ->Iterations(15)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nbv::hw

BENCHMARK_MAIN();
