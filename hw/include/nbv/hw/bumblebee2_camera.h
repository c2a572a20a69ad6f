#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "nbv/core/clock.h"
#include "nbv/core/name_value.h"
#include "nbv/core/stereo_camera.h"
#include "nbv/hw/bumblebee2_frame.h"

namespace nbv::hw {

/// A Point Grey BumbleBee2 on IEEE-1394 (the config's `hw.camera` section).
struct Bumblebee2Options {
  std::uint64_t guid = 0;  ///< camera GUID; 0: the first camera whose model is "Bumblebee2..."
  /// Stereo calibration YAML (`nbv calibrate` output, or camera_matrix + baseline for
  /// already-rectified images). Its size must be the converted size (320x240 by default).
  std::string calibration_path;
  bool first_half_is_left = false;  ///< see Bumblebee2FrameOptions
  std::string bayer_tile = "auto";  ///< "auto" (register 0x1040) or RGGB/GBRG/GRBG/BGGR/mono
  bool downsample = true;           ///< 640x480 -> 320x240 (the paper's resolution)
  int iso_speed_mbps = 400;         ///< 100, 200, 400 or 800
  int dma_buffers = 4;              ///< capture ring size, >= 1
  double grab_timeout_s = 1.0;      ///< Grab() gives up after this (s)

  /// What bayer_tile may be.
  static Choices BayerTileNames() { return {{"auto", "RGGB", "GBRG", "GRBG", "BGGR", "mono"}}; }
  /// The fields and their ranges (name_value.h); the ISO speed is one of the list above.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(guid));
    a->Visit(NBV_NVP(calibration_path), IsPath{});
    a->Visit(NBV_NVP(first_half_is_left));
    a->Visit(NBV_NVP(bayer_tile), BayerTileNames());
    a->Visit(NBV_NVP(downsample));
    a->Visit(NBV_NVP(iso_speed_mbps), Bounds{100, 800});
    a->Visit(NBV_NVP(dma_buffers), Bounds{1, 64});
    a->Visit(NBV_NVP(grab_timeout_s), Bounds{1e-3, 60.0});
  }

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// Opens a BumbleBee2 via libdc1394: Format7 mode 3, RAW16 (colour models) or MONO16 (mono
/// models, sensor-board register 0x1F28), full ROI; each Grab() dequeues a frame and runs
/// ConvertBumblebee2Frame (deinterlace, per-half debayer with the tile of register 0x1040,
/// downsample, left/right order) and the StereoRectifier of the stored calibration.
/// Throws std::runtime_error with a clear message when libdc1394 finds no 1394 bus, no
/// camera, no BumbleBee2 with the GUID, or the mode cannot be set.
std::unique_ptr<StereoCamera> MakeBumblebee2Camera(const Bumblebee2Options& options,
                                                   const Clock* clock = nullptr);

}  // namespace nbv::hw
