#pragma once

#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "nbv/core/backend.h"
#include "nbv/core/bounds_check.h"
#include "nbv/core/name_value.h"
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

  /// The config's `hw:` section (name_value.h), one flat map over the robot and the camera.
  /// A key that sets a field of Er1Options takes its range from Er1Options' Serialize
  /// (BoundsOf); the mount's bounds are the ranges Validate checks.
  template <typename Archive>
  void Serialize(Archive* a) {
    Er1Options& er1 = base.er1;
    SerialPortOptions& port = er1.serial;
    a->Visit(MakeNameValue("er1_port", &port.path));
    VisitWithRangeOf(a, "er1_baud", port, port.baud);
    a->Visit(MakeNameValue("er1_toggle_dtr", &port.toggle_dtr));
    VisitWithRangeOf(a, "metres_per_tick", er1, er1.metres_per_tick);
    VisitWithRangeOf(a, "left_sign", er1, er1.left_sign);
    VisitWithRangeOf(a, "right_sign", er1, er1.right_sign);
    VisitWithRangeOf(a, "reply_timeout_s", er1, er1.reply_timeout_s);
    a->Visit(MakeNameValue("start_angle_rad", &base.initial_ring_angle_rad), Bounds{-1e6, 1e6});
    a->Visit(MakeNameValue("camera_calibration", &camera.calibration_path), IsPath{});
    a->Visit(MakeNameValue("first_half_is_left", &camera.first_half_is_left));
    a->Visit(MakeNameValue("bayer_tile", &camera.bayer_tile), Bumblebee2Options::BayerTileNames());
    a->Visit(NBV_NVP(camera_height_m), Bounds{0.05, 3.0});
    a->Visit(NBV_NVP(camera_pitch_down_rad), Bounds{-1.2, 1.2});
  }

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
