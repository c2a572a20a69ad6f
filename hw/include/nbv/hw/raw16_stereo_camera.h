#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nbv/core/clock.h"
#include "nbv/core/stereo_camera.h"
#include "nbv/hw/bumblebee2_frame.h"

namespace nbv::hw {

/// One RAW16 stereo frame as a BumbleBee2 delivers it.
struct Raw16Frame {
  std::vector<std::uint8_t> bytes;  ///< width * height * 2
  int width = 0;
  int height = 0;
};

/// Produces the next RAW16 frame (an emulated BumbleBee2: e.g. simulator renders passed
/// through MakeBumblebee2Raw16). Throws std::runtime_error when it has none.
using Raw16Source = std::function<Raw16Frame()>;

/// A StereoCamera fed with RAW16 frames from `source`, converted exactly as the real
/// BumbleBee2's (ConvertBumblebee2Frame, then the StereoRectifier of `calibration_path`).
/// Lets tests and emulations run the hardware camera's code path without a camera.
/// `clock` stamps frames (non-owning; nullptr: an internal wall clock).
std::unique_ptr<StereoCamera> MakeRaw16StereoCamera(Raw16Source source,
                                                    const Bumblebee2FrameOptions& frame_options,
                                                    const std::string& calibration_path,
                                                    const Clock* clock = nullptr);

}  // namespace nbv::hw
