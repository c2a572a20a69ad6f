// Rendering cost of the full sim scene (ground, turntable, textured box4 model, robot):
// one stereo pair (left + right, one readback), with and without depth + labels, and a
// whole SimBackend::Grab (physics of one camera period + render + pixel noise).
#include <benchmark/benchmark.h>

#include "nbv/core/stereo_calibration.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"
#include "nbv/sim/stereo_renderer.h"

namespace {

using nbv::sim::RenderRequest;
using nbv::sim::StereoRenderer;

std::string CalibrationPath(int width) {
  return std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_" +
         (width == 320 ? "320x240" : "640x480") + ".yaml";
}

// The scene SimBackend draws, seen from the ring at 1 m.
void BuildScene(StereoRenderer& r) {
  const int ground = r.AddGroundPlane(10.0, 0.5, {0.62, 0.60, 0.56}, {0.50, 0.48, 0.45});
  r.AddInstance(ground, Eigen::Isometry3d::Identity(), 4);
  const int turntable = r.AddCylinder(0.25, 0.10, {0.25, 0.25, 0.28});
  r.AddInstance(turntable, Eigen::Isometry3d::Identity(), 2);
  const int box = r.AddMesh(std::string(NBV_SOURCE_DIR) + "/assets/models/box4/box1.obj");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation().z() = 0.10;
  r.AddInstance(box, X_WO, 1);
}

Eigen::Isometry3d RingCamera() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, -1,  //
      1, 0, 0,                //
      0, -1, 0;
  X_WC.translation() = Eigen::Vector3d(1.0, 0, 0.32);
  return X_WC;
}

void BM_RenderStereoPair(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const bool truth = state.range(1) != 0;
  StereoRenderer renderer(nbv::LoadStereoCalibration(CalibrationPath(width)));
  BuildScene(renderer);
  const Eigen::Isometry3d X_WC = RingCamera();
  const RenderRequest request{truth, truth};
  for (auto _ : state) {
    auto r = renderer.Render(X_WC, request);
    benchmark::DoNotOptimize(r.left.data);
  }
  state.SetLabel(std::to_string(width) + (truth ? " colour+depth+labels" : " colour only"));
}
BENCHMARK(BM_RenderStereoPair)
    ->Args({320, 0})
    ->Args({320, 1})
    ->Args({640, 0})
    ->Args({640, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_SimBackendGrab(benchmark::State& state) {
  nbv::sim::SimOptions options;
  options.model_set = nbv::experiments::LoadModelSet(nbv::sim::DefaultBox4ModelSetPath());
  options.operator_policy.kind = nbv::sim::OperatorKind::kAdversarial;
  nbv::sim::SimBackend backend(options);
  for (auto _ : state) {
    auto frame = backend.camera().Grab();
    benchmark::DoNotOptimize(frame.left.data);
  }
  state.SetLabel("320x240, 1/15 s of physics + render + noise (sigma 2)");
}
BENCHMARK(BM_SimBackendGrab)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
