#include "nbv/core/stereo_camera.h"

#include "nbv/core/check.h"

namespace nbv {

StereoFrame StereoCamera::Grab() {
  StereoFrame frame = DoGrab();
  const cv::Size size = calibration().size;
  NBV_DEMAND(frame.left.size() == size && frame.right.size() == size,
             "StereoCamera returned images whose size differs from its calibration");
  NBV_DEMAND(frame.left.type() == frame.right.type() &&
                 (frame.left.type() == CV_8UC3 || frame.left.type() == CV_8UC1),
             "StereoCamera returned images that are not 8-bit BGR or grey");
  return frame;
}

}  // namespace nbv
