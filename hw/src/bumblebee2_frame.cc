#include "nbv/hw/bumblebee2_frame.h"

#include <dc1394/dc1394.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/core/check.h"

namespace nbv::hw {
namespace {

dc1394color_filter_t Dc1394Filter(BayerTile tile) {
  switch (tile) {
    case BayerTile::kRGGB: return DC1394_COLOR_FILTER_RGGB;
    case BayerTile::kGBRG: return DC1394_COLOR_FILTER_GBRG;
    case BayerTile::kGRBG: return DC1394_COLOR_FILTER_GRBG;
    case BayerTile::kBGGR: return DC1394_COLOR_FILTER_BGGR;
    case BayerTile::kMono: break;
  }
  NBV_DEMAND(false, "mono has no Bayer filter");
  return DC1394_COLOR_FILTER_RGGB;
}

// Channel index (B=0, G=1, R=2) sampled at (row, col) of a 2x2 tile.
int TileChannel(BayerTile tile, int row, int col) {
  const char* names[] = {"RGGB", "GBRG", "GRBG", "BGGR"};
  const char c = names[static_cast<int>(tile)][(row & 1) * 2 + (col & 1)];
  return c == 'B' ? 0 : (c == 'G' ? 1 : 2);
}

cv::Mat Mosaic(const cv::Mat& bgr, BayerTile tile) {
  if (tile == BayerTile::kMono) {
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  cv::Mat out(bgr.size(), CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < bgr.cols; ++c) o[c] = in[c][TileChannel(tile, r, c)];
  }
  return out;
}

}  // namespace

BayerTile BayerTileFromRegister(std::uint32_t value) {
  for (BayerTile t : {BayerTile::kRGGB, BayerTile::kGBRG, BayerTile::kGRBG, BayerTile::kBGGR,
                      BayerTile::kMono}) {
    if (BayerTileRegisterValue(t) == value) return t;
  }
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "BumbleBee2 register 0x1040 = 0x%08x is not a Bayer tile (RGGB 0x52474742, "
                "GBRG 0x47425247, GRBG 0x47524247, BGGR 0x42474752, mono 0x59595959)",
                value);
  throw std::invalid_argument(buf);
}

std::uint32_t BayerTileRegisterValue(BayerTile tile) {
  switch (tile) {
    case BayerTile::kRGGB: return 0x52474742;
    case BayerTile::kGBRG: return 0x47425247;
    case BayerTile::kGRBG: return 0x47524247;
    case BayerTile::kBGGR: return 0x42474752;
    case BayerTile::kMono: return 0x59595959;
  }
  return 0;
}

std::string ToString(BayerTile tile) {
  switch (tile) {
    case BayerTile::kRGGB: return "RGGB";
    case BayerTile::kGBRG: return "GBRG";
    case BayerTile::kGRBG: return "GRBG";
    case BayerTile::kBGGR: return "BGGR";
    case BayerTile::kMono: return "mono";
  }
  return "?";
}

BayerTile ParseBayerTile(const std::string& text) {
  std::string upper = text;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  for (BayerTile t : {BayerTile::kRGGB, BayerTile::kGBRG, BayerTile::kGRBG, BayerTile::kBGGR}) {
    if (upper == ToString(t)) return t;
  }
  if (upper == "MONO") return BayerTile::kMono;
  throw std::invalid_argument("Bayer tile '" + text +
                              "' is not one of RGGB, GBRG, GRBG, BGGR, mono");
}

cv::Mat DeinterlaceStereo(std::span<const std::uint8_t> raw16, int width, int height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0 ||
      raw16.size() != static_cast<std::size_t>(width) * height * 2) {
    throw std::invalid_argument("BumbleBee2 frame: " + std::to_string(raw16.size()) +
                                " bytes do not make a " + std::to_string(width) + "x" +
                                std::to_string(height) + " 16-bit frame with even sides");
  }
  cv::Mat out(2 * height, width, CV_8UC1);
  dc1394video_frame_t in_frame;
  std::memset(&in_frame, 0, sizeof(in_frame));
  in_frame.image = const_cast<std::uint8_t*>(raw16.data());
  in_frame.size[0] = static_cast<std::uint32_t>(width);
  in_frame.size[1] = static_cast<std::uint32_t>(height);
  in_frame.color_coding = DC1394_COLOR_CODING_RAW16;
  in_frame.data_depth = 16;
  in_frame.stride = static_cast<std::uint32_t>(width * 2);
  in_frame.image_bytes = static_cast<std::uint32_t>(raw16.size());
  in_frame.total_bytes = raw16.size();
  in_frame.allocated_image_bytes = raw16.size();
  dc1394video_frame_t out_frame;
  std::memset(&out_frame, 0, sizeof(out_frame));
  out_frame.image = out.data;
  out_frame.allocated_image_bytes = out.total();
  const dc1394error_t err =
      dc1394_deinterlace_stereo_frames(&in_frame, &out_frame, DC1394_STEREO_METHOD_INTERLACED);
  if (err != DC1394_SUCCESS) {
    throw std::runtime_error(std::string("BumbleBee2 frame: dc1394_deinterlace_stereo_frames: ") +
                             dc1394_error_get_string(err));
  }
  // libdc1394 reallocates only when the buffer is too small; it is exactly the right size.
  NBV_DEMAND(out_frame.image == out.data, "libdc1394 reallocated the deinterlace buffer");
  return out;
}

cv::Mat DebayerHalf(const cv::Mat& raw8, BayerTile tile, bool downsample) {
  NBV_DEMAND(raw8.type() == CV_8UC1 && raw8.isContinuous(), "DebayerHalf needs continuous 8-bit");
  if (tile == BayerTile::kMono) {
    if (!downsample) return raw8.clone();
    cv::Mat small;
    cv::resize(raw8, small, cv::Size(raw8.cols / 2, raw8.rows / 2), 0, 0, cv::INTER_AREA);
    return small;
  }
  const dc1394bayer_method_t method =
      downsample ? DC1394_BAYER_METHOD_DOWNSAMPLE : DC1394_BAYER_METHOD_BILINEAR;
  cv::Mat rgb = downsample ? cv::Mat(raw8.rows / 2, raw8.cols / 2, CV_8UC3)
                           : cv::Mat(raw8.rows, raw8.cols, CV_8UC3);
  const dc1394error_t err = dc1394_bayer_decoding_8bit(
      raw8.data, rgb.data, static_cast<std::uint32_t>(raw8.cols),
      static_cast<std::uint32_t>(raw8.rows), Dc1394Filter(tile), method);
  if (err != DC1394_SUCCESS) {
    throw std::runtime_error(std::string("BumbleBee2 frame: dc1394_bayer_decoding_8bit: ") +
                             dc1394_error_get_string(err));
  }
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

StereoImagePair ConvertBumblebee2Frame(std::span<const std::uint8_t> raw16, int width,
                                       int height, const Bumblebee2FrameOptions& options) {
  const cv::Mat stacked = DeinterlaceStereo(raw16, width, height);
  // Each half is a continuous block of the stacked image: debayer them separately.
  const cv::Mat first = stacked.rowRange(0, height);
  const cv::Mat second = stacked.rowRange(height, 2 * height);
  cv::Mat a = DebayerHalf(first, options.tile, options.downsample);
  cv::Mat b = DebayerHalf(second, options.tile, options.downsample);
  if (options.first_half_is_left) return {a, b};
  return {b, a};
}

std::vector<std::uint8_t> MakeBumblebee2Raw16(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                              const Bumblebee2FrameOptions& options) {
  if (left_bgr.type() != CV_8UC3 || right_bgr.type() != CV_8UC3 ||
      left_bgr.size() != right_bgr.size()) {
    throw std::invalid_argument("MakeBumblebee2Raw16: needs two BGR images of the same size");
  }
  const cv::Mat left = Mosaic(left_bgr, options.tile);
  const cv::Mat right = Mosaic(right_bgr, options.tile);
  const cv::Mat& even = options.first_half_is_left ? left : right;
  const cv::Mat& odd = options.first_half_is_left ? right : left;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(left.total()) * 2);
  std::size_t i = 0;
  for (int r = 0; r < left.rows; ++r) {
    for (int c = 0; c < left.cols; ++c) {
      raw[i++] = even.at<std::uint8_t>(r, c);
      raw[i++] = odd.at<std::uint8_t>(r, c);
    }
  }
  return raw;
}

StereoRectifier::StereoRectifier(const std::string& path)
    : path_(path), calibration_(LoadStereoCalibration(path)) {
  // The same checked open as LoadStereoCalibration's (its text check keeps OpenCV's
  // parser from hanging), not a second unchecked cv::FileStorage of the user's file.
  const cv::FileStorage fs = OpenStereoCalibrationFile(path);
  const auto read = [&](const char* key) {
    cv::Mat m;
    const cv::FileNode node = fs[key];
    if (node.empty()) return m;
    // OpenCV allocates rows x cols before it reads the data ("cols: (4" asked for 51 GB in
    // LoadStereoCalibration): the raw matrices are 3x3 or 3x4, a distortion vector has at
    // most 14 coefficients.
    constexpr int kMaxSide = 14;
    const auto side = [&](const char* name) {
      const cv::FileNode n = node.isMap() ? node[name] : cv::FileNode();
      return n.isInt() ? static_cast<int>(n) : 0;
    };
    if (side("rows") < 1 || side("rows") > kMaxSide || side("cols") < 1 ||
        side("cols") > kMaxSide) {
      throw std::runtime_error("stereo calibration '" + path + "': key '" + key +
                               "' must be an !!opencv-matrix with integer rows and cols in [1, " +
                               std::to_string(kMaxSide) + "]");
    }
    try {
      node >> m;
    } catch (const cv::Exception& e) {
      throw std::runtime_error("stereo calibration '" + path + "': key '" + key +
                               "' is not a readable !!opencv-matrix (" + e.err + ")");
    }
    return m;
  };
  const cv::Mat M1 = read("M1"), D1 = read("D1"), M2 = read("M2"), D2 = read("D2");
  const cv::Mat R1 = read("R1"), R2 = read("R2"), P1 = read("P1"), P2 = read("P2");
  const bool any = !M1.empty() || !R1.empty() || !P1.empty();
  const bool all = !M1.empty() && !D1.empty() && !M2.empty() && !D2.empty() && !R1.empty() &&
                   !R2.empty() && !P1.empty() && !P2.empty();
  if (any && !all) {
    throw std::runtime_error("stereo calibration '" + path +
                             "': raw calibration incomplete: needs all of M1, D1, M2, D2, R1, "
                             "R2, P1, P2 (or none, for already-rectified images)");
  }
  if (!all) return;
  cv::initUndistortRectifyMap(M1, D1, R1, P1, calibration_.size, CV_16SC2, map1_left_, map2_left_);
  cv::initUndistortRectifyMap(M2, D2, R2, P2, calibration_.size, CV_16SC2, map1_right_, map2_right_);
}

StereoImagePair StereoRectifier::Rectify(const StereoImagePair& raw) const {
  if (raw.left.size() != calibration_.size || raw.right.size() != calibration_.size) {
    throw std::invalid_argument("stereo calibration '" + path_ + "' is for " +
                                std::to_string(calibration_.size.width) + "x" +
                                std::to_string(calibration_.size.height) + " images, got " +
                                std::to_string(raw.left.cols) + "x" + std::to_string(raw.left.rows));
  }
  if (!remaps()) return raw;
  StereoImagePair out;
  cv::remap(raw.left, out.left, map1_left_, map2_left_, cv::INTER_LINEAR);
  cv::remap(raw.right, out.right, map1_right_, map2_right_, cv::INTER_LINEAR);
  return out;
}

}  // namespace nbv::hw
