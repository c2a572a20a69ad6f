// One 320x240 stereo frame through the perception front end (issue 5 benchmark): SIFT on
// both images, epipolar matching, sub-pixel disparity, triangulation (and, with a
// database, matching to it). The frame is a rendered box4 scene as the robot sees it:
// box1 on the ground 1 m away, two faces in view, 2 grey levels of pixel noise.
// The first argument is the OpenCV thread count (cv::setNumThreads); where there is a
// second, it is the detector (0 StereoDetector::kReference, 1 kFast: the same matches).
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>

#include <filesystem>
#include <memory>

#include "../perception/rendered_scene.h"
#include "nbv/core/detection_region.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/stereo_feature_extractor.h"
#include "nbv/core/training.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace nbv {
namespace {

const test::Scene& BenchScene() {
  static const test::Scene scene = [] {
    const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    return test::Render(test::Bumblebee320(),
                        std::string(NBV_SOURCE_DIR) + "/assets/models/box4/box1.obj", X_WO,
                        test::CameraAround(X_WO, 0.6, 1.15));
  }();
  return scene;
}

void BM_SiftOneImage(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const StereoFrame& f = BenchScene().frame;
  cv::Mat grey;
  cv::cvtColor(f.left, grey, cv::COLOR_BGR2GRAY);
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  for (auto _ : state) {
    sift->detectAndCompute(grey, cv::noArray(), kp, desc);
    benchmark::DoNotOptimize(desc.data);
  }
  state.counters["keypoints"] = static_cast<double>(kp.size());
}
BENCHMARK(BM_SiftOneImage)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

StereoFeatureOptions DetectorOptions(int64_t arg) {
  StereoFeatureOptions o;
  o.detector = arg == 0 ? StereoDetector::kReference : StereoDetector::kFast;
  return o;
}

void BM_ExtractStereoFrame(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const StereoCalibration calib = test::Bumblebee320();
  const StereoFrame& f = BenchScene().frame;
  const StereoFeatureExtractor extractor(DetectorOptions(state.range(1)));
  size_t n = 0;
  for (auto _ : state) {
    const Measurement m = extractor.Extract(f, calib);
    n = m.features.size();
    benchmark::DoNotOptimize(m.features.data());
  }
  state.counters["features"] = static_cast<double>(n);
}
BENCHMARK(BM_ExtractStereoFrame)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// The frame detected only where box1 is (StereoRegion from PredictStereoRegion at its
// true pose, no covariance, the default 16 px margin). Args: detector (0 kReference,
// 1 kFast), then the region's pad_px: -1 the whole frame (no region), 10000 OpenCV's mask on
// the whole image (no crop). One OpenCV thread.
void BM_ExtractStereoFrameInRegion(benchmark::State& state) {
  cv::setNumThreads(1);
  const StereoCalibration calib = test::Bumblebee320();
  const StereoFrame& f = BenchScene().frame;
  const StereoFeatureExtractor extractor(DetectorOptions(state.range(0)));
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.15, -0.15, 0.0), Eigen::Vector3d(0.15, 0.15, 0.4));
  std::optional<StereoRegion> region =
      PredictStereoRegion({{box, X_WO, Matrix6d::Zero()}}, test::CameraAround(X_WO, 0.6, 1.15),
                          calib, DetectionRegionOptions{});
  if (!region) {
    state.SkipWithError("the box is not in view");
    return;
  }
  if (state.range(1) < 0) {
    region.reset();
  } else {
    region->pad_px = static_cast<int>(state.range(1));
  }
  size_t n = 0;
  for (auto _ : state) {
    const Measurement m = extractor.Extract(f, calib, nullptr, region);
    n = m.features.size();
    benchmark::DoNotOptimize(m.features.data());
  }
  state.counters["features"] = static_cast<double>(n);
  if (region) {
    state.counters["left_area"] = region->left.area() / static_cast<double>(calib.size.area());
    state.counters["right_area"] = region->right.area() / static_cast<double>(calib.size.area());
  }
}
BENCHMARK(BM_ExtractStereoFrameInRegion)
    ->ArgsProduct({{0, 1}, {-1, 8, 16, 32, 10000}})
    ->Unit(benchmark::kMillisecond);

// The box4 database with the default training; trained once and kept in the temp directory
// (retrained when the model set changes).
const ModelDatabase& Box4Database() {
  static const ModelDatabase db = [] {
    const ModelSet set = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
    const std::string path =
        (std::filesystem::temp_directory_path() / "nbv_bench_frame_box4.nbvdb").string();
    return LoadOrTrainModelDatabase(
        path, set,
        [&set] {
          sim::SimOptions sim;
          sim.model_set = set;
          return sim::MakeSimTrainingStage(sim);
        },
        TrainingOptions{});
  }();
  return db;
}

// The whole front end of one agent cycle: stereo features, then Best-Bin-First matching to
// all four models (ModelMatcher defaults: one kd-tree per model, 64 checks). Third
// argument 1: identity-consistent matching instead (UseIdentities, as the tracker does by
// default: MultiModelTrackerOptions::identity_matching).
void BM_FrameWithDatabaseMatching(benchmark::State& state) {
  const ModelDatabase& db = Box4Database();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const StereoCalibration calib = test::Bumblebee320();
  const StereoFrame& f = BenchScene().frame;
  const StereoFeatureExtractor extractor(DetectorOptions(state.range(1)));
  ModelMatcher matcher(db, ModelMatcherOptions{});
  if (state.range(2) == 1) matcher.UseIdentities();
  size_t matches = 0;
  for (auto _ : state) {
    const Measurement m = extractor.Extract(f, calib);
    const auto all = matcher.Match(m);
    matches = 0;
    for (const auto& per_model : all) matches += per_model.size();
    benchmark::DoNotOptimize(all.data());
  }
  state.counters["matches"] = static_cast<double>(matches);
}
BENCHMARK(BM_FrameWithDatabaseMatching)->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// Database matching alone (the measurement extracted once). Second argument: 0 Best-Bin-
// First, 1 brute force; third: 1 identity-consistent matching (UseIdentities, the
// tracker's default), 0 per model.
void BM_DatabaseMatching(benchmark::State& state) {
  const ModelDatabase& db = Box4Database();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const Measurement m = StereoFeatureExtractor().Extract(BenchScene().frame, test::Bumblebee320());
  ModelMatcherOptions options;
  options.method = state.range(1) == 0 ? ModelMatcherOptions::Method::kBestBinFirst
                                       : ModelMatcherOptions::Method::kBruteForce;
  ModelMatcher matcher(db, options);
  if (state.range(2) == 1) matcher.UseIdentities();
  for (auto _ : state) {
    const auto all = matcher.Match(m);
    benchmark::DoNotOptimize(all.data());
  }
  state.counters["features"] = static_cast<double>(m.features.size());
}
BENCHMARK(BM_DatabaseMatching)->ArgsProduct({{1}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
