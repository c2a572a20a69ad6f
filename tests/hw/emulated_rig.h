#pragma once
// The hardware code path without hardware: an ER-1 emulator on a pty driven by Er1Base, and
// an emulated BumbleBee2 whose frames the simulator's renderer draws at 640x480 from the
// emulated robot's true pose, mosaiced and interleaved into RAW16, then converted by the
// real camera's path (deinterlace, per-half debayer, downsample to 320x240, rectifier).
// Composed by MakeHwBackend exactly as on the robot. For the end-to-end hardware test.

#include <memory>
#include <string>

#include "nbv/core/action_space.h"
#include "nbv/core/backend.h"
#include "nbv/hw/er1_emulator.h"
#include "nbv/hw/hw_backend.h"
#include "nbv/hw/raw16_stereo_camera.h"
#include "nbv/sim/stereo_renderer.h"

namespace nbv::test {

inline std::string Calibration320Path() {
  return std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";
}

/// The full-resolution calibration whose 2x2 area downsampling is `c320` exactly
/// (a 320x240 pixel centre u sits at 2u + 0.5 in the 640x480 image).
inline StereoCalibration Upsampled(const StereoCalibration& c320) {
  StereoCalibration c = c320;
  c.K(0, 0) *= 2;
  c.K(1, 1) *= 2;
  c.K(0, 2) = 2 * c320.K(0, 2) + 0.5;
  c.K(1, 2) = 2 * c320.K(1, 2) + 0.5;
  c.size = cv::Size(2 * c320.size.width, 2 * c320.size.height);
  return c;
}

struct EmulatedRig {
  /// A robot starting at `ring_angle_rad` on a ring of `radius_m`; the scene is whatever
  /// `populate` adds to the renderer (meshes and instances).
  EmulatedRig(double radius_m, double ring_angle_rad,
              const std::function<void(sim::StereoRenderer&)>& populate) {
    options.base.follower.ring_radius_m = radius_m;
    options.base.initial_ring_angle_rad = ring_angle_rad;
    // The bound, generous (test machines are loaded); the adaptive timeout below it, as users
    // get it.
    options.base.er1.reply_timeout_s = 0.6;
    options.base.handle_stop_signals = false;
    options.camera.calibration_path = Calibration320Path();
    hw::Er1EmulatorOptions emulated;
    emulated.initial_X_WB = RingBasePose(ring_angle_rad, radius_m);
    emulator = std::make_unique<hw::Er1Emulator>(emulated);
    options.base.er1.serial.path = emulator->port_path();
    renderer = std::make_unique<sim::StereoRenderer>(
        Upsampled(LoadStereoCalibration(Calibration320Path())));
    populate(*renderer);
    frame_options.tile = hw::BayerTile::kBGGR;
    backend = hw::MakeHwBackend(options, [this](const Clock& clock) {
      hw::Raw16Source source = [this] {
        const Eigen::Isometry3d X_WC = emulator->true_X_WB() * options.X_BC();
        const sim::RenderedStereo views = renderer->Render(X_WC, {false, false});
        return hw::Raw16Frame{hw::MakeBumblebee2Raw16(views.left, views.right, frame_options),
                              views.left.cols, views.left.rows};
      };
      return hw::MakeRaw16StereoCamera(source, frame_options, Calibration320Path(), &clock);
    });
  }

  hw::HwBackendOptions options;
  hw::Bumblebee2FrameOptions frame_options;
  std::unique_ptr<hw::Er1Emulator> emulator;
  std::unique_ptr<sim::StereoRenderer> renderer;
  std::unique_ptr<Backend> backend;  // declared last: destroyed first (stops the robot)
};

}  // namespace nbv::test
