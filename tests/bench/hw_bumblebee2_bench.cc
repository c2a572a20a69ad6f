// BumbleBee2 frame conversion: one 640x480 RAW16 stereo frame to a rectified 320x240 pair.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/hw/bumblebee2_frame.h"

namespace nbv::hw {
namespace {

cv::Mat Scene(std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(480, 640, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 3.0);
  return img;
}

std::vector<std::uint8_t> Frame(const Bumblebee2FrameOptions& o) {
  return MakeBumblebee2Raw16(Scene(1), Scene(2), o);
}

// A raw calibration with distortion and a slight rotation, so rectification really remaps.
std::string CalibrationFile() {
  const std::string path = "/tmp/nbv_bench_bb2_calib.yaml";
  const cv::Size size(320, 240);
  cv::Mat M = (cv::Mat_<double>(3, 3) << 256, 0, 160, 0, 256, 120, 0, 0, 1);
  cv::Mat D = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0, 0, 0);
  cv::Mat R, T = (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
  cv::Rodrigues(cv::Mat(cv::Vec3d(0.004, 0.01, 0.002)), R);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(M, D, M, D, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  fs << "image_width" << size.width << "image_height" << size.height;
  fs << "M1" << M << "D1" << D << "M2" << M << "D2" << D << "R1" << R1 << "R2" << R2;
  fs << "P1" << P1 << "P2" << P2;
  return path;
}

void BM_Deinterlace(benchmark::State& state) {
  const Bumblebee2FrameOptions o;
  const auto raw = Frame(o);
  for (auto _ : state) benchmark::DoNotOptimize(DeinterlaceStereo(raw, 640, 480).data);
}
BENCHMARK(BM_Deinterlace)->Unit(benchmark::kMillisecond);

void BM_ConvertToPair320(benchmark::State& state) {
  const Bumblebee2FrameOptions o;
  const auto raw = Frame(o);
  for (auto _ : state) benchmark::DoNotOptimize(ConvertBumblebee2Frame(raw, 640, 480, o).left.data);
}
BENCHMARK(BM_ConvertToPair320)->Unit(benchmark::kMillisecond);

void BM_ConvertAndRectifyPair320(benchmark::State& state) {
  const Bumblebee2FrameOptions o;
  const auto raw = Frame(o);
  const StereoRectifier rectifier(CalibrationFile());
  for (auto _ : state) {
    benchmark::DoNotOptimize(rectifier.Rectify(ConvertBumblebee2Frame(raw, 640, 480, o)).left.data);
  }
}
BENCHMARK(BM_ConvertAndRectifyPair320)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nbv::hw

BENCHMARK_MAIN();
