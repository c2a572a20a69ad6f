#pragma once

#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "nbv/core/backend.h"
#include "nbv/hw/bumblebee2_camera.h"
#include "nbv/hw/er1_base.h"

namespace nbv::hw {

/// The config's `hw:` section: the ER-1, the BumbleBee2 and how the camera is mounted.
struct HwBackendOptions {
  Er1BaseOptions base;        ///< serial link, robot constants, ring follower, watchdog
  Bumblebee2Options camera;   ///< GUID, calibration file, left/right order, Bayer tile
  /// Left camera mount, as the simulator's (sim::SimOptions): optical centre this high
  /// above the ground (m), looking along +y_B (the ring centre when driving
  /// counter-clockwise), pitched down by this (rad); optical x = base x.
  double camera_height_m = 0.32;
  double camera_pitch_down_rad = 0.0;

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
  /// X_BC: the left camera's optical frame C in the base frame B.
  Eigen::Isometry3d X_BC() const;
};

/// Makes the camera of a hardware backend, stamping with the backend's clock.
using CameraFactory = std::function<std::unique_ptr<StereoCamera>(const Clock& clock)>;

/// The real robot: Er1Base on the serial port, the BumbleBee2 via libdc1394, wall time.
/// The camera is opened first, so a missing camera fails before the robot is touched.
/// Throws std::invalid_argument for bad options, std::runtime_error (naming the device)
/// when the camera or the ER-1 cannot be opened.
std::unique_ptr<Backend> MakeHwBackend(const HwBackendOptions& options);
/// The same with another camera (an emulated BumbleBee2 via MakeRaw16StereoCamera, a
/// recording): `options.camera` is ignored.
std::unique_ptr<Backend> MakeHwBackend(const HwBackendOptions& options,
                                       const CameraFactory& make_camera);

}  // namespace nbv::hw
