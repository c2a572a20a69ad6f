// Benchmarks of the core (issue 3): one planning decision in the paper's configuration
// (4 models, 36 ring candidates, N = 100, 500 particles, about 60 features in view), its
// growth with the number of models, the fast path against the literal reference, and the
// per-frame filter update.
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include "nbv/core/action_space.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/synthetic_world.h"
#include "planner_rig.h"
#include "test_view_grid.h"

namespace nbv {
namespace {

constexpr double kRingRadius = 1.0;
constexpr int kFeaturesPerFace = 30;

// A world of `num_models` shared-face boxes and its database, built once per size.
struct World {
  explicit World(int num_models)
      : world(SyntheticWorld::SharedFaceBoxes(num_models, SyntheticWorldOptions{},
                                              kFeaturesPerFace)),
        db(world.BuildDatabase(test::TestViewGrid(), 2)) {}
  SyntheticWorld world;
  ModelDatabase db;
};

const World& GetWorld(int num_models) {
  static std::map<int, std::unique_ptr<World>> worlds;
  auto& w = worlds[num_models];
  if (!w) w = std::make_unique<World>(num_models);
  return *w;
}

Odometry AtRingAngle(double angle) {
  Odometry o;
  o.ring_angle_rad = angle;
  o.X_WB = RingBasePose(angle, kRingRadius);
  return o;
}

// The robot at 45 deg sees two shared faces (about 2 x 30 x 0.9 features plus outliers).
const Eigen::Isometry3d kX_WO = Pose6{0.02, -0.01, 0.0, 0.0, 0.0, 0.0}.ToIsometry();
constexpr double kStartAngle = M_PI / 4;

using Rig = test::PlannerRig;

// OpenCV's thread count (which the fast planner scores candidates on) for one benchmark.
class ScopedThreads {
 public:
  explicit ScopedThreads(int threads) : saved_(cv::getNumThreads()) { cv::setNumThreads(threads); }
  ~ScopedThreads() { cv::setNumThreads(saved_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

std::unique_ptr<Rig> MakePlanner(const World& w, NextBestViewPlannerOptions::Mode mode,
                                                 int num_particles, int num_samples,
                                                 int num_positions, bool evidence_weighting = true) {
  RingActionSpaceOptions ring;
  ring.ring_radius_m = kRingRadius;
  ring.num_positions = num_positions;
  NextBestViewPlannerOptions po;
  po.mode = mode;
  po.num_samples = num_samples;
  MultiModelTrackerOptions to;
  to.filter.num_particles = num_particles;
  to.evidence.enabled = evidence_weighting;
  auto planner = std::make_unique<Rig>(w.db, std::make_unique<RingActionSpace>(ring), po, to);
  const Eigen::Isometry3d X_WC = AtRingAngle(kStartAngle).X_WB * ring.X_BC;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 3; ++k) {
    planner->tracker.Update(w.world.Observe(0, kX_WO, X_WC, 0.5 * k, rng), X_WC);
  }
  return planner;
}

// One decision (Algorithm 1), fast path, 500 particles, N = 100, 36 candidates; the
// second argument is the OpenCV thread count the candidates are scored on (the decision is
// the same bit for bit with any).
void BM_DecisionFast(benchmark::State& state) {
  const int num_models = static_cast<int>(state.range(0));
  const ScopedThreads threads(static_cast<int>(state.range(1)));
  const World& w = GetWorld(num_models);
  auto planner = MakePlanner(w, NextBestViewPlannerOptions::Mode::kFast, 500, 100, 36);
  const Odometry odo = AtRingAngle(kStartAngle);
  for (auto _ : state) {
    Decision d = planner->SelectAction(odo);
    benchmark::DoNotOptimize(d.chosen);
  }
  state.counters["models"] = num_models;
}
BENCHMARK(BM_DecisionFast)
    ->ArgNames({"models", "threads"})
    ->Args({4, 1})
    ->Args({4, 2})
    ->Args({16, 1})
    ->Args({64, 1})
    ->Args({256, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same decision with the paper's independent points (evidence weighting off): what
// the calibrated belief's exponent costs the planner, compared in the same run.
void BM_DecisionFastIndependentPoints(benchmark::State& state) {
  const int num_models = static_cast<int>(state.range(0));
  const ScopedThreads threads(1);  // as BM_DecisionFast/4/1
  const World& w = GetWorld(num_models);
  auto planner = MakePlanner(w, NextBestViewPlannerOptions::Mode::kFast, 500, 100, 36, false);
  const Odometry odo = AtRingAngle(kStartAngle);
  for (auto _ : state) {
    Decision d = planner->SelectAction(odo);
    benchmark::DoNotOptimize(d.chosen);
  }
  state.counters["models"] = num_models;
}
BENCHMARK(BM_DecisionFastIndependentPoints)->Arg(4)->Unit(benchmark::kMillisecond);

// F2 for one candidate (the distinguishing face comes into view), paper configuration,
// in both modes: the ratio of the two is the fast path's speed-up.
void ExpectedEntropyOneCandidate(benchmark::State& state, NextBestViewPlannerOptions::Mode mode) {
  const World& w = GetWorld(4);
  auto planner = MakePlanner(w, mode, 500, 100, 36);
  const auto candidates = planner->planner.CalcPossibleControlActions(AtRingAngle(kStartAngle));
  const CandidateAction& u = candidates[18];  // +180 deg
  std::mt19937_64 rng(9);
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner->planner.CalcExpectedEntropy(planner->tracker, u, rng));
  }
}
void BM_ExpectedEntropyFast(benchmark::State& state) {
  ExpectedEntropyOneCandidate(state, NextBestViewPlannerOptions::Mode::kFast);
}
void BM_ExpectedEntropyReference(benchmark::State& state) {
  ExpectedEntropyOneCandidate(state, NextBestViewPlannerOptions::Mode::kReference);
}
BENCHMARK(BM_ExpectedEntropyFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpectedEntropyReference)->Unit(benchmark::kMillisecond)->Iterations(1);

// A whole decision in both modes on a configuration small enough for the reference:
// 4 models, 6 candidates, N = 20, 100 particles.
void DecisionSmall(benchmark::State& state, NextBestViewPlannerOptions::Mode mode) {
  const ScopedThreads threads(1);  // the reference is serial: compare like with like
  const World& w = GetWorld(4);
  auto planner = MakePlanner(w, mode, 100, 20, 6);
  const Odometry odo = AtRingAngle(kStartAngle);
  for (auto _ : state) {
    Decision d = planner->SelectAction(odo);
    benchmark::DoNotOptimize(d.chosen);
  }
}
void BM_DecisionSmallFast(benchmark::State& state) {
  DecisionSmall(state, NextBestViewPlannerOptions::Mode::kFast);
}
void BM_DecisionSmallReference(benchmark::State& state) {
  DecisionSmall(state, NextBestViewPlannerOptions::Mode::kReference);
}
BENCHMARK(BM_DecisionSmallFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecisionSmallReference)->Unit(benchmark::kMillisecond)->Iterations(1);

// 16 frames of true model 0 from the start pose, and the camera pose they were taken from.
struct StartFrames {
  Eigen::Isometry3d X_WC;
  std::vector<Measurement> frames;
};
StartFrames FramesAtStart(const World& w) {
  RingActionSpaceOptions ring;
  StartFrames f{AtRingAngle(kStartAngle).X_WB * ring.X_BC, {}};
  std::mt19937_64 rng(4);
  for (int k = 0; k < 16; ++k) f.frames.push_back(w.world.Observe(0, kX_WO, f.X_WC, 0, rng));
  return f;
}

// Feeds the frames in turn, 0.1 s apart, to tracker.Update once per iteration.
void RunTrackerUpdates(benchmark::State& state, MultiModelTracker& tracker, const StartFrames& f) {
  double t = 10.0;
  size_t k = 0;
  for (auto _ : state) {
    Measurement m = f.frames[k++ % f.frames.size()];
    m.stamp_s = (t += 0.1);
    benchmark::DoNotOptimize(tracker.Update(m, f.X_WC));
  }
}

// F1 per frame: descriptor matching to 4 models and 4 particle-filter updates.
void BM_CalcCurrentEntropy(benchmark::State& state) {
  const World& w = GetWorld(4);
  auto planner = MakePlanner(w, NextBestViewPlannerOptions::Mode::kFast, 500, 100, 36);
  const StartFrames f = FramesAtStart(w);
  RunTrackerUpdates(state, planner->tracker, f);
  state.counters["features"] = static_cast<double>(f.frames[0].features.size());
}
BENCHMARK(BM_CalcCurrentEntropy)->Unit(benchmark::kMillisecond);

// F1's tracker update alone (matching, the shared support's predict and update, 4 models,
// 500 particles). Arg 0, the defaults: the pose update weighs the particles without the
// view table's detection terms, both likelihoods in one pass over the matches
// (MeasurementModel::LogLikelihoodPair); 1: with them (pose_negative_information, one
// likelihood); 2: pose_common_mode_marginal (the pose likelihood with the common error
// marginalised, two to four passes over the residuals to centre it on the shift's mode, the
// evidence's likelihood with the shared terms); 3: the defaults with every model's terms
// evaluated on their own (share_identical_terms false, the reference of the shared terms).
void BM_TrackerUpdate(benchmark::State& state) {
  const World& w = GetWorld(4);
  MultiModelTrackerOptions to;
  to.pose_negative_information = state.range(0) == 1;
  to.pose_common_mode_marginal = state.range(0) == 2;
  to.share_identical_terms = state.range(0) != 3;
  MultiModelTracker tracker(w.db, to);
  RunTrackerUpdates(state, tracker, FramesAtStart(w));
}
BENCHMARK(BM_TrackerUpdate)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// One PoseFilter: predict + update with precomputed matches (500 particles).
void BM_PoseFilterUpdate(benchmark::State& state) {
  const World& w = GetWorld(4);
  MultiModelTrackerOptions to;
  to.filter.num_particles = static_cast<int>(state.range(0));
  ModelMatcher matcher(w.db, to.matcher);
  PoseFilter filter(w.db.model(0), to.filter, to.measurement, 1);
  filter.Initialize(Pose6::FromIsometry(kX_WO));
  RingActionSpaceOptions ring;
  const Eigen::Isometry3d X_WC = AtRingAngle(kStartAngle).X_WB * ring.X_BC;
  std::mt19937_64 rng(4);
  const Measurement m = w.world.Observe(0, kX_WO, X_WC, 0, rng);
  const auto matches = matcher.MatchModel(m, 0);
  for (auto _ : state) {
    filter.Predict(0.1);
    benchmark::DoNotOptimize(filter.Update(m, matches, X_WC));
  }
  state.counters["matches"] = static_cast<double>(matches.size());
}
BENCHMARK(BM_PoseFilterUpdate)->Arg(500)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
