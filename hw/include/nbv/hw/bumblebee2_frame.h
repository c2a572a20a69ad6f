#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "nbv/core/stereo_calibration.h"

namespace nbv::hw {

/// Colour filter layout of a sensor (BumbleBee2 register 0x1040), or a mono sensor.
enum class BayerTile { kRGGB, kGBRG, kGRBG, kBGGR, kMono };

/// Register 0x1040 holds the tile as ASCII: RGGB 0x52474742, GBRG 0x47425247, GRBG
/// 0x47524247, BGGR 0x42474752, mono 0x59595959. Throws std::invalid_argument naming the
/// value otherwise.
BayerTile BayerTileFromRegister(std::uint32_t value);
std::uint32_t BayerTileRegisterValue(BayerTile tile);
/// "RGGB", "GBRG", "GRBG", "BGGR", "mono".
std::string ToString(BayerTile tile);
/// Parses ToString's names (case-insensitive); throws std::invalid_argument listing them.
BayerTile ParseBayerTile(const std::string& text);

/// How a BumbleBee2 stereo frame is turned into an image pair.
struct Bumblebee2FrameOptions {
  BayerTile tile = BayerTile::kBGGR;  ///< from register 0x1040 on a real camera
  /// Which deinterlaced half is the left camera. Depends on the endianness register
  /// 0x1048 and differs between drivers (Point Grey's example takes the first half as the
  /// right image), so it is a config flag.
  bool first_half_is_left = false;
  /// DC1394_BAYER_METHOD_DOWNSAMPLE (colour) or 2x2 averaging (mono): 640x480 -> 320x240,
  /// the paper's resolution. Off: full resolution (colour by bilinear demosaicing).
  bool downsample = true;
};

/// A left/right image pair (8-bit BGR or grey), not yet rectified.
struct StereoImagePair {
  cv::Mat left;
  cv::Mat right;
};

/// dc1394_deinterlace_stereo_frames: a width x height RAW16/MONO16 frame (each 16-bit
/// pixel one byte from each sensor; `raw16` is width*height*2 bytes) becomes a width x
/// 2*height 8-bit image, even bytes in the top half, odd bytes in the bottom half.
/// Throws std::invalid_argument when the buffer size does not match.
cv::Mat DeinterlaceStereo(std::span<const std::uint8_t> raw16, int width, int height);

/// Demosaics one half (debayering each half separately: the stacked buffer would bleed
/// colours across the seam). Colour: dc1394_bayer_decoding_8bit, returned as BGR.
cv::Mat DebayerHalf(const cv::Mat& raw8, BayerTile tile, bool downsample);

/// Deinterlace + per-half debayer + left/right order.
StereoImagePair ConvertBumblebee2Frame(std::span<const std::uint8_t> raw16, int width,
                                       int height, const Bumblebee2FrameOptions& options);

/// The inverse, for tests and emulated cameras: the RAW16 bytes a BumbleBee2 sends when its
/// left and right sensors (same size, BGR) see these images (each mosaiced with `tile`, or
/// converted to grey for kMono).
std::vector<std::uint8_t> MakeBumblebee2Raw16(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                              const Bumblebee2FrameOptions& options);

/// Rectification with a stored calibration. A file written by `nbv calibrate` carries the
/// raw stereo calibration (M1, D1, M2, D2, R1, R2, P1, P2): images are remapped with
/// cv::initUndistortRectifyMap. A file with only `camera_matrix` and `baseline` describes
/// images that are already rectified: they pass through unchanged.
class StereoRectifier {
 public:
  /// Reads `path` (std::runtime_error naming the file and key on bad input).
  explicit StereoRectifier(const std::string& path);

  /// Rectifies a pair whose size must equal the calibration's (std::invalid_argument).
  StereoImagePair Rectify(const StereoImagePair& raw) const;
  const StereoCalibration& calibration() const { return calibration_; }
  /// False for an already-rectified (pass-through) calibration.
  bool remaps() const { return !map1_left_.empty(); }

 private:
  std::string path_;
  StereoCalibration calibration_;
  cv::Mat map1_left_, map2_left_, map1_right_, map2_right_;
};

}  // namespace nbv::hw
