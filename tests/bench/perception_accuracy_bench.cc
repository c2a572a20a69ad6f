// Accuracy beside speed for the stereo front end (issue 13): each detector's time on a
// pair, with counters for the number of stereo points and the percentage within 1 px of
// the true disparity. Pairs: Middlebury Cones (450x375, real photographs, structured-light
// truth; tests/data/middlebury_cones) and the rendered box4 frame of perception_frame_bench
// (320x240, renderer's depth). Argument: 0 plain OpenCV SIFT on both images with a ratio
// test (no epipolar constraint), 1 StereoDetector::kReference, 2 kFast. One thread.
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include <string>
#include <vector>

#include "../perception/rendered_scene.h"
#include "../perception/stereo_accuracy.h"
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

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
