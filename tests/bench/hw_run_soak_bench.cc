// Soak of the hardware run path on the emulated rig (tests/hw/emulated_rig.h: Er1Base over
// the ER-1 emulator's pty, a simulator-fed BumbleBee2): `nbv run`'s experiment runner on
// paper_box4.yaml, run after run, each ended by one serial fault injected at a random
// moment (seeded) of a random kind:
//   drop     the last byte of a reply is lost (short reply)
//   lost     a command byte is lost (the RCM never replies)
//   corrupt  a reply's checksum byte is wrong
//   stall    the RCM stops reading and replying for 1 s (longer than the 0.6 s bound)
//   unplug   the port hangs up; a new pty appears at the same path after 0.2 s
// For each fault it records the time from the injection to the emulator latching velocity
// zero on both axes (when the motors were moving; "idle" otherwise) and checks the run
// directory as written (ended_by "fault", or "duration" for a run that recovered) (tests/common/run_directory_check.h): whole CSV rows with the
// header's columns, numbers that parse, frames up to the fault, summary.json agreeing with
// the CSVs. A run directory that passes is deleted; one that fails is
// kept and named on stderr.
//
// Flags (before Google Benchmark's own):
//   --soak_s=S      run time to accumulate over all runs, s (default 60; the soak is
//                   3600). On this path time is wall time: S seconds take S plus set-up.
//   --soak_seed=N   the faults' seed (default 1)
//   --soak_out=DIR  where run directories and the database go (default /tmp/nbv_run_soak)
//   --soak_csv=PATH one row per fault (default DIR/faults.csv)
// Counters: faults, stopped_median_ms / p90 / max over faults while moving, moving_faults,
// invalid_dirs (run directories with a problem), not_stopped (motors still moving 5 s after
// the fault), recovered (the driver took the glitch for a late reply and the run went on to
// its duration, 20 s past the fault), spontaneous (the run faulted by itself before the
// injection: the watchdog's stalled control loop on a loaded machine; its directory is
// checked too), run_s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "emulated_rig.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"
#include "run_directory_check.h"
#include "wait_for.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

double g_soak_s = 60.0;
unsigned g_seed = 1;
std::string g_out = "/tmp/nbv_run_soak";
std::string g_csv;

enum Fault { kDrop, kLost, kCorrupt, kStall, kUnplug, kFaultKinds };
const char* const kFaultNames[kFaultKinds] = {"drop", "lost", "corrupt", "stall", "unplug"};

void Inject(hw::Er1Emulator& e, int fault) {
  switch (fault) {
    case kDrop: e.DropReplyBytes(1); break;
    case kLost: e.DropCommandBytes(1); break;
    case kCorrupt: e.CorruptReplies(1); break;
    case kStall: e.Stall(1.0); break;
    default: e.Disconnect(0.2); break;
  }
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct FaultResult {
  int index = 0;
  int kind = 0;
  double fault_t = 0.0;      ///< backend clock (the CSVs' t) at the injection, s
  bool moving = false;       ///< motors moving when it was injected
  double stopped_ms = -1.0;  ///< injection to both axes at zero (moving only), ms
  bool stopped = false;      ///< motors stopped within 5 s
  std::string ended_by;      ///< summary.json's ended_by ("" when none)
  double run_s = 0.0;        ///< last frame's t
  int frames = 0;
  bool spontaneous = false;  ///< the run faulted by itself before the injection
  std::vector<std::string> problems;
};

// One run on a fresh rig, ended by `kind` injected `delay_s` into it.
FaultResult RunOnce(int index, int kind, double delay_s, const std::string& database) {
  FaultResult r;
  r.index = index;
  r.kind = kind;
  const std::string config_path =
      std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml";
  // 20 s past the fault: a run the fault does not end (recovered) ends then.
  experiments::ExperimentConfig c = experiments::LoadExperimentConfig(
      config_path, {"database=" + database, "backend=hw",
                    "duration_s=" + std::to_string(delay_s + 20.0),
                    "seed=" + std::to_string(index + 1)});
  const ModelSpec& truth = c.model_set.models[c.true_model];
  const Eigen::Isometry3d X_WO = c.sim.InitialX_WO();
  test::EmulatedRig rig(c.ring_radius_m, 0.0, [&](sim::StereoRenderer& s) {
    s.AddInstance(s.AddGroundPlane(4.0, 0.5, {0.55, 0.55, 0.5}, {0.4, 0.4, 0.38}),
                  Eigen::Isometry3d::Identity(), 4);
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.translation() = X_WO.translation() - Eigen::Vector3d(0, 0, c.sim.base_height_m);
    s.AddInstance(s.AddCylinder(c.sim.base_radius_m, c.sim.base_height_m, {0.2, 0.2, 0.22}),
                  X_WT, 2);
    s.AddInstance(s.AddMesh(truth.mesh_path), X_WO, 1);
  });
  hw::Er1Emulator& emulator = *rig.emulator;
  const double clock0 = rig.backend->clock().Now();
  const Steady::time_point steady0 = Steady::now();
  experiments::RunOptions options;
  char name[32];
  std::snprintf(name, sizeof(name), "run_%04d", index);
  options.out_dir = (fs::path(g_out) / name).string();
  fs::remove_all(options.out_dir);
  options.figures = false;
  options.progress = false;

  std::atomic<bool> run_over{false};
  Steady::time_point injected{};
  std::thread injector([&] {
    const Steady::time_point at = steady0 + std::chrono::duration_cast<Steady::duration>(
                                                std::chrono::duration<double>(delay_s));
    while (Steady::now() < at) {
      if (run_over.load()) return;  // ended before the fault (set-up failed): no injection
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.moving = !emulator.motors_stopped();
    injected = Steady::now();
    Inject(emulator, kind);
    r.stopped = test::WaitFor(
        [&] {
          if (!emulator.motors_stopped()) return false;
          return !r.moving || (emulator.stopped_at() && *emulator.stopped_at() >= injected);
        },
        5.0);
    if (r.stopped && r.moving) {
      r.stopped_ms =
          std::chrono::duration<double, std::milli>(*emulator.stopped_at() - injected).count();
    }
  });
  std::string error;
  try {
    experiments::RunExperiment(c, options, std::move(rig.backend), nullptr);
  } catch (const std::exception& e) {
    error = e.what();
  }
  run_over = true;
  injector.join();
  if (injected == Steady::time_point{}) {
    // The run faulted on its own first (on a loaded machine: the watchdog's stalled control
    // loop, a reply later than reply_timeout_s). Counted apart; its directory is checked
    // all the same.
    r.spontaneous = true;
    const test::RunDirectoryCheck check = test::CheckRunDirectory(options.out_dir, "fault");
    r.problems = check.problems;
    r.ended_by = check.summary.is_object() ? check.summary.value("ended_by", std::string()) : "";
    r.frames = check.frames;
    r.run_s = check.last_frame_t;
    r.stopped = emulator.motors_stopped();
    std::cerr << "hw_run_soak: " << options.out_dir << ": faulted before the injection: "
              << error << "\n";
    for (const std::string& p : r.problems) std::cerr << "  " << p << "\n";
    if (r.problems.empty()) fs::remove_all(options.out_dir);
    return r;
  }
  r.fault_t = clock0 + std::chrono::duration<double>(injected - steady0).count();
  // A run ends by the fault, or, when the driver took the glitch for a late reply and went
  // on (a lost byte while the robot stood still), by its duration: "recovered".
  const bool recovered = error.empty();
  const test::RunDirectoryCheck check =
      test::CheckRunDirectory(options.out_dir, recovered ? "duration" : "fault");
  r.problems = check.problems;
  r.ended_by = check.summary.is_object() ? check.summary.value("ended_by", std::string()) : "";
  r.frames = check.frames;
  r.run_s = check.last_frame_t;
  // Every frame the agent processed is in frames.csv (summary.json's count, checked above);
  // this checks the run went on to the fault: no frame is captured while a decision is
  // computed (up to ~0.7 s on a loaded machine), hence the second of slack.
  if (check.last_frame_t < r.fault_t - check.max_frame_gap_s - 1.0) {
    r.problems.push_back("frames.csv ends at t " + std::to_string(check.last_frame_t) +
                         ", more than a frame interval + 1 s before the fault at " +
                         std::to_string(r.fault_t));
  }
  if (!recovered && error.find("ER-1 on '" + emulator.port_path() + "'") == std::string::npos) {
    r.problems.push_back("the run did not end by the fault: '" + error + "'");
  }
  if (r.problems.empty()) {
    fs::remove_all(options.out_dir);
  } else {
    std::cerr << "hw_run_soak: " << options.out_dir << " (" << kFaultNames[kind] << "):\n";
    for (const std::string& p : r.problems) std::cerr << "  " << p << "\n";
  }
  return r;
}

void BM_RunSoak(benchmark::State& state) {
  fs::create_directories(g_out);
  const std::string database = (fs::path(g_out) / "box4.nbvdb").string();
  {  // The database of paper_box4's model set, trained in simulation once.
    const experiments::ExperimentConfig sim = experiments::LoadExperimentConfig(
        std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml",
        {"database=" + database});
    experiments::PrepareDatabase(sim, false);
  }
  const std::string csv_path = g_csv.empty() ? (fs::path(g_out) / "faults.csv").string() : g_csv;
  std::mt19937_64 rng(g_seed);
  std::uniform_int_distribution<int> kind_of(0, kFaultKinds - 1);
  std::uniform_real_distribution<double> delay_of(3.0, 30.0);  // into the run, s
  std::vector<FaultResult> results;
  for (auto _ : state) {
    std::ofstream csv(csv_path);
    csv << "fault,kind,fault_t,moving,stopped_ms,stopped,ended_by,run_s,frames,spontaneous,"
           "problems\n"
        << std::flush;
    double run_s = 0.0;
    for (int i = 0; run_s < g_soak_s; ++i) {
      const int kind = kind_of(rng);
      const double delay_s = delay_of(rng);
      FaultResult r = RunOnce(i, kind, delay_s, database);
      run_s += std::max(0.0, r.run_s);
      csv << r.index << "," << kFaultNames[r.kind] << "," << r.fault_t << "," << r.moving << ","
          << r.stopped_ms << "," << r.stopped << "," << r.ended_by << "," << r.run_s << ","
          << r.frames << "," << r.spontaneous << "," << r.problems.size() << "\n"
          << std::flush;
      results.push_back(std::move(r));
    }
    state.SetIterationTime(run_s);
  }
  std::vector<double> stopped_ms;
  std::vector<std::vector<double>> by_kind(kFaultKinds);
  int moving = 0, invalid = 0, not_stopped = 0, recovered = 0, spontaneous = 0;
  double total_s = 0.0;
  for (const FaultResult& r : results) {
    total_s += std::max(0.0, r.run_s);
    if (!r.problems.empty()) ++invalid;
    if (!r.stopped) ++not_stopped;
    if (r.ended_by == "duration") ++recovered;
    if (r.spontaneous) ++spontaneous;
    if (r.moving && r.stopped) {
      ++moving;
      stopped_ms.push_back(r.stopped_ms);
      by_kind[r.kind].push_back(r.stopped_ms);
    }
  }
  state.counters["faults"] = static_cast<double>(results.size());
  state.counters["moving_faults"] = moving;
  state.counters["stopped_median_ms"] = Quantile(stopped_ms, 0.5);
  state.counters["stopped_p90_ms"] = Quantile(stopped_ms, 0.9);
  state.counters["stopped_max_ms"] = Quantile(stopped_ms, 1.0);
  for (int k = 0; k < kFaultKinds; ++k) {
    state.counters[std::string(kFaultNames[k]) + "_median_ms"] = Quantile(by_kind[k], 0.5);
    state.counters[std::string(kFaultNames[k]) + "_max_ms"] = Quantile(by_kind[k], 1.0);
  }
  state.counters["invalid_dirs"] = invalid;
  state.counters["not_stopped"] = not_stopped;
  state.counters["recovered"] = recovered;
  state.counters["spontaneous"] = spontaneous;
  state.counters["run_s"] = total_s;
  std::cerr << "hw_run_soak: " << results.size() << " faults over " << total_s
            << " s of runs; one row each in " << csv_path << "\n";
}
BENCHMARK(BM_RunSoak)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// Takes the --soak_* flags out of argv; a malformed one is an error naming it.
void ParseSoakFlags(int* argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < *argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&a](const std::string& flag) -> const char* {
      return a.rfind(flag + "=", 0) == 0 ? a.c_str() + flag.size() + 1 : nullptr;
    };
    char* end = nullptr;
    const char* soak_s = value("--soak_s");
    const char* seed = value("--soak_seed");
    const char* out = value("--soak_out");
    const char* csv = value("--soak_csv");
    if (soak_s != nullptr) {
      g_soak_s = std::strtod(soak_s, &end);
      if (*soak_s == '\0' || *end != '\0' || !(g_soak_s > 0.0)) {
        std::cerr << "hw_run_soak: --soak_s = '" << soak_s << "' must be a number of seconds > 0\n";
        std::exit(2);
      }
    } else if (seed != nullptr) {
      g_seed = static_cast<unsigned>(std::strtoul(seed, &end, 10));
      if (*seed == '\0' || *end != '\0') {
        std::cerr << "hw_run_soak: --soak_seed = '" << seed << "' must be an unsigned integer\n";
        std::exit(2);
      }
    } else if (out != nullptr) {
      g_out = out;
    } else if (csv != nullptr) {
      g_csv = csv;
    } else {
      argv[kept++] = argv[i];
    }
  }
  *argc = kept;
}

}  // namespace
}  // namespace nbv

int main(int argc, char** argv) {
  nbv::ParseSoakFlags(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
