// One 320x240 stereo frame through the perception front end (issue 5 benchmark): SIFT on
// both images, epipolar matching, sub-pixel disparity, triangulation (and, with a
// database, matching to it). The frame is a rendered box4 scene as the robot sees it:
// box1 on the ground 1 m away, two faces in view, 2 grey levels of pixel noise.
// The argument is the OpenCV thread count (cv::setNumThreads).
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>

#include "../perception/rendered_scene.h"
#include "nbv/core/stereo_feature_extractor.h"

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

void BM_ExtractStereoFrame(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const StereoCalibration calib = test::Bumblebee320();
  const StereoFrame& f = BenchScene().frame;
  const StereoFeatureExtractor extractor;
  size_t n = 0;
  for (auto _ : state) {
    const Measurement m = extractor.Extract(f, calib);
    n = m.features.size();
    benchmark::DoNotOptimize(m.features.data());
  }
  state.counters["features"] = static_cast<double>(n);
}
BENCHMARK(BM_ExtractStereoFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace nbv

BENCHMARK_MAIN();
