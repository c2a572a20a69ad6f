#include "nbv/hw/hw_backend.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"

namespace nbv::hw {
namespace {

class HwBackend final : public Backend {
 public:
  HwBackend(const HwBackendOptions& options, const CameraFactory& make_camera)
      : clock_(MakeWallClock()), X_BC_(options.X_BC()) {
    camera_ = make_camera(*clock_);
    if (camera_ == nullptr) throw std::invalid_argument("MakeHwBackend: the camera factory returned null");
    base_ = std::make_unique<Er1Base>(options.base, clock_.get());
  }

 private:
  BackendKind DoKind() const override { return BackendKind::kHw; }
  StereoCamera& DoCamera() override { return *camera_; }
  MobileBase& DoBase() override { return *base_; }
  const Clock& DoClock() const override { return *clock_; }
  Eigen::Isometry3d DoX_BC() const override { return X_BC_; }

  std::unique_ptr<Clock> clock_;
  Eigen::Isometry3d X_BC_;
  std::unique_ptr<StereoCamera> camera_;
  std::unique_ptr<Er1Base> base_;  // destroyed first: the motors stop before anything else
};

}  // namespace

void HwBackendOptions::Validate() const {
  base.Validate();
  camera.Validate();
  ThrowUnlessInBounds(*this, "hw.");
}

Eigen::Isometry3d HwBackendOptions::X_BC() const {
  Eigen::Matrix3d R_BC_level;
  R_BC_level << 1, 0, 0,  //
      0, 0, 1,            //
      0, -1, 0;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() =
      R_BC_level * Eigen::AngleAxisd(-camera_pitch_down_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_BC.translation() = Eigen::Vector3d(0, 0, camera_height_m);
  return X_BC;
}

std::unique_ptr<Backend> MakeHwBackend(const HwBackendOptions& options) {
  options.Validate();
  const Bumblebee2Options camera = options.camera;
  return MakeHwBackend(options, [camera](const Clock& clock) {
    return MakeBumblebee2Camera(camera, &clock);
  });
}

std::unique_ptr<Backend> MakeHwBackend(const HwBackendOptions& options,
                                       const CameraFactory& make_camera) {
  options.base.Validate();
  HwBackendOptions checked = options;
  if (checked.camera.calibration_path.empty()) checked.camera.calibration_path = "(unused)";
  checked.Validate();
  return std::make_unique<HwBackend>(options, make_camera);
}

}  // namespace nbv::hw
