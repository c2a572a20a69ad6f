#include "nbv/hw/raw16_stereo_camera.h"

#include <stdexcept>

namespace nbv::hw {
namespace {

class Raw16StereoCamera final : public StereoCamera {
 public:
  Raw16StereoCamera(Raw16Source source, const Bumblebee2FrameOptions& frame_options,
                    const std::string& calibration_path, const Clock* clock)
      : source_(std::move(source)), frame_options_(frame_options), rectifier_(calibration_path) {
    if (!source_) throw std::invalid_argument("Raw16StereoCamera: the frame source is empty");
    if (clock == nullptr) {
      own_clock_ = MakeWallClock();
      clock = own_clock_.get();
    }
    clock_ = clock;
  }

 private:
  StereoFrame DoGrab() override {
    const Raw16Frame raw = source_();
    const double stamp = clock_->Now();
    const StereoImagePair pair =
        ConvertBumblebee2Frame(raw.bytes, raw.width, raw.height, frame_options_);
    const StereoImagePair rectified = rectifier_.Rectify(pair);
    return StereoFrame{rectified.left, rectified.right, stamp};
  }
  const StereoCalibration& DoCalibration() const override { return rectifier_.calibration(); }

  Raw16Source source_;
  Bumblebee2FrameOptions frame_options_;
  StereoRectifier rectifier_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_ = nullptr;
};

}  // namespace

std::unique_ptr<StereoCamera> MakeRaw16StereoCamera(Raw16Source source,
                                                    const Bumblebee2FrameOptions& frame_options,
                                                    const std::string& calibration_path,
                                                    const Clock* clock) {
  return std::make_unique<Raw16StereoCamera>(std::move(source), frame_options, calibration_path,
                                             clock);
}

}  // namespace nbv::hw
