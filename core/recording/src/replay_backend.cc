#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "nbv/core/recording.h"
#include "recording_format.h"

namespace nbv {
namespace fs = std::filesystem;
namespace {

struct RecordedFrame {
  int index = 0;
  double stamp_s = 0.0;
  bool idle = false;
  Odometry odometry;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> true_X_WO;
  std::optional<Eigen::Isometry3d> true_X_WB;
};

class ReplayBackend;

class ReplayCamera final : public StereoCamera {
 public:
  explicit ReplayCamera(ReplayBackend& owner) : owner_(owner) {}

 private:
  StereoFrame DoGrab() override;
  const StereoCalibration& DoCalibration() const override;
  ReplayBackend& owner_;
};

class ReplayBase final : public MobileBase {
 public:
  explicit ReplayBase(ReplayBackend& owner) : owner_(owner) {}

 private:
  void DoExecute(const RingAction&) override {}
  bool DoIsIdle() const override;
  Odometry DoGetOdometry() const override;
  void DoStop() noexcept override {}
  ReplayBackend& owner_;
};

class ReplayClock final : public Clock {
 public:
  explicit ReplayClock(const ReplayBackend& owner) : owner_(owner) {}

 private:
  double DoNow() const override;
  const ReplayBackend& owner_;
};

class ReplayBackend final : public Backend {
 public:
  explicit ReplayBackend(const std::string& dir)
      : dir_(dir), camera_(*this), base_(*this), clock_(*this) {
    const fs::path csv = fs::path(dir_) / "recording.csv";
    std::ifstream in(csv);
    if (!in) {
      throw std::runtime_error("replay: '" + csv.string() +
                               "' not found (record one with nbv run --record DIR)");
    }
    calibration_ = LoadStereoCalibration((fs::path(dir_) / "calibration.yaml").string());
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_number;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      RecordedFrame f;
      try {
        int idle = 0;
        row >> f.index >> f.stamp_s >> idle >> f.odometry.ring_angle_rad;
        if (!row) throw std::invalid_argument("short row");
        f.idle = idle != 0;
        f.odometry.stamp_s = f.stamp_s;
        const auto X_WB = internal::ParsePose(row);
        if (!X_WB) throw std::invalid_argument("no odometry pose");
        f.odometry.X_WB = *X_WB;
        row >> f.odometry.left_wheel_m >> f.odometry.right_wheel_m;
        const auto X_BC = internal::ParsePose(row);
        if (!X_BC) throw std::invalid_argument("no camera mount");
        f.X_BC = *X_BC;
        f.true_X_WO = internal::ParsePose(row);
        f.true_X_WB = internal::ParsePose(row);
        if (!row) throw std::invalid_argument("short row");
      } catch (const std::exception& e) {
        throw std::runtime_error("replay: " + csv.string() + ":" + std::to_string(line_number) +
                                 ": malformed row (" + e.what() + ")");
      }
      frames_.push_back(f);
    }
    if (frames_.empty()) throw std::runtime_error("replay: " + csv.string() + " holds no frames");
  }

  StereoFrame Grab() {
    if (next_ >= static_cast<int>(frames_.size())) {
      throw std::runtime_error("replay '" + dir_ + "': the recording ends after " +
                               std::to_string(frames_.size()) + " frames");
    }
    current_ = next_++;
    const RecordedFrame& f = frames_[current_];
    StereoFrame frame;
    const fs::path left = fs::path(dir_) / internal::FrameName("left", f.index);
    const fs::path right = fs::path(dir_) / internal::FrameName("right", f.index);
    frame.left = cv::imread(left.string(), cv::IMREAD_UNCHANGED);
    frame.right = cv::imread(right.string(), cv::IMREAD_UNCHANGED);
    if (frame.left.empty() || frame.right.empty()) {
      throw std::runtime_error("replay: cannot read " + left.string() + " or " + right.string());
    }
    frame.stamp_s = f.stamp_s;
    return frame;
  }
  const RecordedFrame& current() const { return frames_[std::max(current_, 0)]; }
  const StereoCalibration& calibration() const { return calibration_; }
  double last_stamp_s() const { return frames_.back().stamp_s; }

 private:
  BackendKind DoKind() const override { return BackendKind::kReplay; }
  StereoCamera& DoCamera() override { return camera_; }
  MobileBase& DoBase() override { return base_; }
  const Clock& DoClock() const override { return clock_; }
  Eigen::Isometry3d DoX_BC() const override { return current().X_BC; }
  std::optional<Eigen::Isometry3d> DoTrueX_WO() const override { return current().true_X_WO; }
  std::optional<Eigen::Isometry3d> DoTrueX_WB() const override { return current().true_X_WB; }

  std::string dir_;
  StereoCalibration calibration_;
  std::vector<RecordedFrame> frames_;
  int next_ = 0;
  int current_ = -1;
  ReplayCamera camera_;
  ReplayBase base_;
  ReplayClock clock_;
};

StereoFrame ReplayCamera::DoGrab() { return owner_.Grab(); }
const StereoCalibration& ReplayCamera::DoCalibration() const { return owner_.calibration(); }
bool ReplayBase::DoIsIdle() const { return owner_.current().idle; }
Odometry ReplayBase::DoGetOdometry() const { return owner_.current().odometry; }
double ReplayClock::DoNow() const { return owner_.current().stamp_s; }

}  // namespace

std::unique_ptr<Backend> MakeReplayBackend(const std::string& dir) {
  return std::make_unique<ReplayBackend>(dir);
}

double RecordingDuration(const std::string& dir) { return ReplayBackend(dir).last_stamp_s(); }

}  // namespace nbv
