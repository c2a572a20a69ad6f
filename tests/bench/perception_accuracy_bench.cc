// Accuracy beside speed for the stereo front end (issue 13): each detector's time on a
// pair, with counters for the number of stereo points and the percentage within 1 px of
// the true disparity. Pairs: Middlebury Cones (450x375, real photographs, structured-light
// truth; tests/data/middlebury_cones) and the rendered box4 frame of perception_frame_bench
// (320x240, renderer's depth). Argument: 0 plain OpenCV SIFT on both images with a ratio
// test (no epipolar constraint), 1 StereoDetector::kReference, 2 kFast. One thread.
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../perception/rendered_scene.h"
#include "../perception/stereo_accuracy.h"
#include "nbv/core/detection_region.h"
#include "nbv/core/stereo_feature_extractor.h"

namespace nbv {
namespace {

const test::DisparityTruthPair& Cones() {
  static const test::DisparityTruthPair p = test::MiddleburyCones();
  return p;
}

const test::DisparityTruthPair& RenderedBox1() {
  static const test::DisparityTruthPair p = [] {
    const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    const StereoCalibration calib = test::Bumblebee320();
    const test::Scene s =
        test::Render(calib, std::string(NBV_SOURCE_DIR) + "/assets/models/box4/box1.obj", X_WO,
                     test::CameraAround(X_WO, 0.6, 1.15));
    test::DisparityTruthPair out;
    cv::cvtColor(s.frame.left, out.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(s.frame.right, out.right, cv::COLOR_BGR2GRAY);
    out.disparity = test::DisparityFromDepth(s.depth, calib);
    return out;
  }();
  return p;
}

void Run(benchmark::State& state, const test::DisparityTruthPair& pair) {
  cv::setNumThreads(1);
  if (pair.left.empty()) {
    state.SkipWithError("stereo pair missing");
    return;
  }
  const int variant = static_cast<int>(state.range(0));
  StereoFeatureOptions o;
  o.detector = variant == 2 ? StereoDetector::kFast : StereoDetector::kReference;
  const StereoFeatureExtractor extractor(o);
  std::vector<cv::Point3d> points;
  for (auto _ : state) {
    points = variant == 0 ? test::PlainSiftRatioMatches(pair.left, pair.right)
                          : test::StereoPoints(extractor.Match(pair.left, pair.right));
    benchmark::DoNotOptimize(points.data());
  }
  const test::DisparityAccuracy a = test::Score(points, pair.disparity);
  state.counters["points"] = a.matches;
  state.counters["scored"] = a.scored;
  state.counters["within_1px_pct"] = 100.0 * a.fraction_within_1px();
}

void BM_StereoAccuracyCones(benchmark::State& state) { Run(state, Cones()); }
BENCHMARK(BM_StereoAccuracyCones)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoAccuracyRendered(benchmark::State& state) { Run(state, RenderedBox1()); }
BENCHMARK(BM_StereoAccuracyRendered)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The rendered pair detected only where box1 is (planner.roi's StereoRegion at its true
// pose, no covariance, default margins), against the whole frame's points inside the same
// left rectangle (counter full_inside_within_1px_pct). Argument: 1 kReference, 2 kFast.
void BM_StereoAccuracyRenderedInRegion(benchmark::State& state) {
  cv::setNumThreads(1);
  const test::DisparityTruthPair& pair = RenderedBox1();
  StereoFeatureOptions o;
  o.detector = state.range(0) == 2 ? StereoDetector::kFast : StereoDetector::kReference;
  const StereoFeatureExtractor extractor(o);
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.15, -0.15, 0.0), Eigen::Vector3d(0.15, 0.15, 0.4));
  const std::optional<StereoRegion> region =
      PredictStereoRegion({{box, X_WO, Matrix6d::Zero()}}, test::CameraAround(X_WO, 0.6, 1.15),
                          test::Bumblebee320(), DetectionRegionOptions{});
  if (!region) {
    state.SkipWithError("the box is not in view");
    return;
  }
  std::vector<cv::Point3d> points;
  for (auto _ : state) {
    points = test::StereoPoints(extractor.Match(pair.left, pair.right, nullptr, region));
    benchmark::DoNotOptimize(points.data());
  }
  std::vector<cv::Point3d> full_inside;
  for (const cv::Point3d& p : test::StereoPoints(extractor.Match(pair.left, pair.right))) {
    if (region->left.contains(cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))))) {
      full_inside.push_back(p);
    }
  }
  const test::DisparityAccuracy a = test::Score(points, pair.disparity);
  const test::DisparityAccuracy f = test::Score(full_inside, pair.disparity);
  state.counters["points"] = a.matches;
  state.counters["scored"] = a.scored;
  state.counters["within_1px_pct"] = 100.0 * a.fraction_within_1px();
  state.counters["full_inside_points"] = f.matches;
  state.counters["full_inside_within_1px_pct"] = 100.0 * f.fraction_within_1px();
}
BENCHMARK(BM_StereoAccuracyRenderedInRegion)->DenseRange(1, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
