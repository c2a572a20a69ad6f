#pragma once

#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_frame.h"

namespace nbv {

/// A source of rectified stereo pairs: the simulator's renderer, a BumbleBee2, a recording.
/// Public methods are non-virtual and check what the implementation returns.
class StereoCamera {
 public:
  virtual ~StereoCamera() = default;
  StereoCamera(const StereoCamera&) = delete;
  StereoCamera& operator=(const StereoCamera&) = delete;

  /// Captures the next pair. Throws std::runtime_error (naming the device) when the device
  /// fails; aborts if an implementation returns images that break StereoFrame's contract.
  StereoFrame Grab();

  /// The rectified calibration every grabbed frame obeys.
  const StereoCalibration& calibration() const { return DoCalibration(); }

 protected:
  StereoCamera() = default;
  virtual StereoFrame DoGrab() = 0;
  virtual const StereoCalibration& DoCalibration() const = 0;
};

}  // namespace nbv
