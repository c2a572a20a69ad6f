#include "nbv/hw/bumblebee2_camera.h"

#include <dc1394/dc1394.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "nbv/core/bounds_check.h"

namespace nbv::hw {
namespace {

constexpr std::uint64_t kSensorBoardRegister = 0x1F28;
constexpr std::uint64_t kBayerTileRegister = 0x1040;

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("BumbleBee2 camera: " + what);
}

std::string Guid(std::uint64_t guid) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%016llx", static_cast<unsigned long long>(guid));
  return buf;
}

class Bumblebee2Camera final : public StereoCamera {
 public:
  Bumblebee2Camera(const Bumblebee2Options& options, const Clock* clock)
      : options_(options), rectifier_(options.calibration_path) {
    if (clock == nullptr) {
      own_clock_ = MakeWallClock();
      clock = own_clock_.get();
    }
    clock_ = clock;
    Open();
  }

  ~Bumblebee2Camera() override { Close(); }

 private:
  void Open() {
    bus_ = dc1394_new();
    if (bus_ == nullptr) {
      Fail("libdc1394 cannot reach an IEEE-1394 stack (dc1394_new failed): is a FireWire "
           "card present, the firewire-ohci module loaded and /dev/fw* readable?");
    }
    dc1394camera_list_t* list = nullptr;
    if (dc1394_camera_enumerate(bus_, &list) != DC1394_SUCCESS || list == nullptr) {
      Close();
      Fail("libdc1394 could not enumerate cameras (no IEEE-1394 bus?)");
    }
    std::string seen;
    for (std::uint32_t i = 0; i < list->num && camera_ == nullptr; ++i) {
      dc1394camera_t* c = dc1394_camera_new_unit(bus_, list->ids[i].guid, list->ids[i].unit);
      if (c == nullptr) continue;
      const std::string model = c->model != nullptr ? c->model : "";
      seen += (seen.empty() ? "" : ", ") + model + " " + Guid(c->guid);
      const bool wanted = options_.guid == 0 ? model.rfind("Bumblebee2", 0) == 0
                                             : c->guid == options_.guid;
      if (wanted) {
        camera_ = c;
      } else {
        dc1394_camera_free(c);
      }
    }
    const std::uint32_t count = list->num;
    dc1394_camera_free_list(list);
    if (camera_ == nullptr) {
      Close();
      if (count == 0) Fail("no IEEE-1394 camera found on the bus");
      Fail("no " + (options_.guid == 0 ? std::string("camera whose model starts with "
                                                     "\"Bumblebee2\"")
                                       : "camera with GUID " + Guid(options_.guid)) +
           " (found: " + seen + ")");
    }
    std::uint32_t sensor = 0, tile_register = 0;
    if (dc1394_get_control_register(camera_, kSensorBoardRegister, &sensor) != DC1394_SUCCESS) {
      Close();
      Fail("cannot read the sensor-board register 0x1F28");
    }
    const std::uint32_t model_nibble = sensor & 0xF;
    const bool mono = model_nibble == 0xB || model_nibble == 0xD;
    if (model_nibble < 0xA || model_nibble > 0xD) {
      Close();
      Fail("sensor-board register 0x1F28 = " + Guid(sensor) + " is not a BumbleBee2 model");
    }
    frame_options_.first_half_is_left = options_.first_half_is_left;
    frame_options_.downsample = options_.downsample;
    if (options_.bayer_tile == "auto") {
      if (mono) {
        frame_options_.tile = BayerTile::kMono;
      } else {
        if (dc1394_get_control_register(camera_, kBayerTileRegister, &tile_register) !=
            DC1394_SUCCESS) {
          Close();
          Fail("cannot read the Bayer tile register 0x1040");
        }
        frame_options_.tile = BayerTileFromRegister(tile_register);
      }
    } else {
      frame_options_.tile = ParseBayerTile(options_.bayer_tile);
    }
    const dc1394speed_t speed = options_.iso_speed_mbps == 100   ? DC1394_ISO_SPEED_100
                                : options_.iso_speed_mbps == 200 ? DC1394_ISO_SPEED_200
                                : options_.iso_speed_mbps == 800 ? DC1394_ISO_SPEED_800
                                                                 : DC1394_ISO_SPEED_400;
    if (speed == DC1394_ISO_SPEED_800) {
      dc1394_video_set_operation_mode(camera_, DC1394_OPERATION_MODE_1394B);
    }
    const dc1394video_mode_t mode = DC1394_VIDEO_MODE_FORMAT7_3;
    const dc1394color_coding_t coding = mono ? DC1394_COLOR_CODING_MONO16 : DC1394_COLOR_CODING_RAW16;
    if (dc1394_video_set_iso_speed(camera_, speed) != DC1394_SUCCESS ||
        dc1394_video_set_mode(camera_, mode) != DC1394_SUCCESS ||
        dc1394_format7_set_roi(camera_, mode, coding, DC1394_USE_MAX_AVAIL, 0, 0,
                               DC1394_USE_MAX_AVAIL, DC1394_USE_MAX_AVAIL) != DC1394_SUCCESS) {
      Close();
      Fail("cannot set Format7 mode 3 " + std::string(mono ? "MONO16" : "RAW16") +
           " at " + std::to_string(options_.iso_speed_mbps) + " Mb/s");
    }
    if (dc1394_capture_setup(camera_, static_cast<std::uint32_t>(options_.dma_buffers),
                             DC1394_CAPTURE_FLAGS_DEFAULT) != DC1394_SUCCESS) {
      Close();
      Fail("dc1394_capture_setup failed (is another program using the camera?)");
    }
    capturing_ = true;
    if (dc1394_video_set_transmission(camera_, DC1394_ON) != DC1394_SUCCESS) {
      Close();
      Fail("cannot start isochronous transmission");
    }
  }

  void Close() noexcept {
    if (camera_ != nullptr) {
      if (capturing_) {
        dc1394_video_set_transmission(camera_, DC1394_OFF);
        dc1394_capture_stop(camera_);
      }
      dc1394_camera_free(camera_);
    }
    camera_ = nullptr;
    capturing_ = false;
    if (bus_ != nullptr) dc1394_free(bus_);
    bus_ = nullptr;
  }

  StereoFrame DoGrab() override {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(options_.grab_timeout_s);
    dc1394video_frame_t* frame = nullptr;
    while (frame == nullptr) {
      if (dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_POLL, &frame) != DC1394_SUCCESS) {
        Fail("dc1394_capture_dequeue failed");
      }
      if (frame != nullptr) break;
      if (std::chrono::steady_clock::now() > deadline) {
        Fail("no frame within " + std::to_string(options_.grab_timeout_s) + " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    // The DMA ring hands out the oldest frame: skip to the newest so a moving robot
    // perceives where it is now.
    while (frame->frames_behind > 0) {
      dc1394_capture_enqueue(camera_, frame);
      frame = nullptr;
      if (dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_WAIT, &frame) != DC1394_SUCCESS ||
          frame == nullptr) {
        Fail("dc1394_capture_dequeue failed");
      }
    }
    const double stamp = clock_->Now();
    StereoImagePair pair;
    try {
      pair = ConvertBumblebee2Frame(
          std::span<const std::uint8_t>(frame->image, frame->image_bytes),
          static_cast<int>(frame->size[0]), static_cast<int>(frame->size[1]), frame_options_);
    } catch (...) {
      dc1394_capture_enqueue(camera_, frame);
      throw;
    }
    dc1394_capture_enqueue(camera_, frame);
    const StereoImagePair rectified = rectifier_.Rectify(pair);
    return StereoFrame{rectified.left, rectified.right, stamp};
  }

  const StereoCalibration& DoCalibration() const override { return rectifier_.calibration(); }

  Bumblebee2Options options_;
  StereoRectifier rectifier_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_ = nullptr;
  Bumblebee2FrameOptions frame_options_;
  dc1394_t* bus_ = nullptr;
  dc1394camera_t* camera_ = nullptr;
  bool capturing_ = false;
};

}  // namespace

void Bumblebee2Options::Validate() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& allowed) {
    throw std::invalid_argument("hw.camera." + field + " = " + value + " is invalid: " + allowed);
  };
  if (calibration_path.empty()) bad("calibration_path", "\"\"", "a stereo calibration YAML is required");
  ThrowUnlessInBounds(*this, "hw.camera.");
  if (bayer_tile != "auto") {
    try {
      ParseBayerTile(bayer_tile);
    } catch (const std::invalid_argument&) {
      bad("bayer_tile", bayer_tile, "must be auto, RGGB, GBRG, GRBG, BGGR or mono");
    }
  }
  if (iso_speed_mbps != 100 && iso_speed_mbps != 200 && iso_speed_mbps != 400 &&
      iso_speed_mbps != 800) {
    bad("iso_speed_mbps", std::to_string(iso_speed_mbps), "must be 100, 200, 400 or 800");
  }
}

std::unique_ptr<StereoCamera> MakeBumblebee2Camera(const Bumblebee2Options& options,
                                                   const Clock* clock) {
  options.Validate();
  return std::make_unique<Bumblebee2Camera>(options, clock);
}

}  // namespace nbv::hw
