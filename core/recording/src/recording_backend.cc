#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "nbv/core/recording.h"
#include "recording_format.h"

namespace nbv {
namespace fs = std::filesystem;
namespace {

class RecordingBackend;

class RecordingCamera final : public StereoCamera {
 public:
  explicit RecordingCamera(RecordingBackend& owner) : owner_(owner) {}

 private:
  StereoFrame DoGrab() override;
  const StereoCalibration& DoCalibration() const override;
  RecordingBackend& owner_;
};

class RecordingBase final : public MobileBase {
 public:
  explicit RecordingBase(RecordingBackend& owner) : owner_(owner) {}

 private:
  void DoExecute(const RingAction& action) override;
  bool DoIsIdle() const override;
  Odometry DoGetOdometry() const override;
  void DoStop() noexcept override;
  std::optional<std::string> DoFaultMessage() const override;
  RecordingBackend& owner_;
};

class RecordingBackend final : public Backend {
 public:
  RecordingBackend(std::unique_ptr<Backend> inner, const std::string& dir)
      : inner_(std::move(inner)), dir_(dir), camera_(*this), base_(*this) {
    if (!inner_) throw std::invalid_argument("MakeRecordingBackend: no backend to record");
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw std::runtime_error("recording '" + dir_ + "': cannot create: " + ec.message());
    if (fs::exists(fs::path(dir_) / "recording.csv")) {
      throw std::runtime_error("recording '" + dir_ + "' already holds a recording; choose another --record");
    }
    SaveStereoCalibration(inner_->camera().calibration(), (fs::path(dir_) / "calibration.yaml").string());
    rows_.open(fs::path(dir_) / "recording.csv");
    commands_.open(fs::path(dir_) / "commands.csv");
    if (!rows_ || !commands_) throw std::runtime_error("recording '" + dir_ + "': cannot write");
    rows_ << "# frame stamp idle ring_angle X_WB(3x4) left_wheel right_wheel X_BC(3x4) true_X_WO(3x4) true_X_WB(3x4)\n";
    commands_ << "frame target_angle_rad linear_speed_mps turn_rate_radps\n";
  }

  StereoFrame Grab() {
    StereoFrame frame = inner_->camera().Grab();
    ++frame_;
    const std::string left = (fs::path(dir_) / internal::FrameName("left", frame_)).string();
    const std::string right = (fs::path(dir_) / internal::FrameName("right", frame_)).string();
    if (!cv::imwrite(left, frame.left) || !cv::imwrite(right, frame.right)) {
      throw std::runtime_error("recording '" + dir_ + "': cannot write " + left);
    }
    const Odometry o = inner_->base().GetOdometry();
    char head[128];
    std::snprintf(head, sizeof(head), "%d %.17g %d %.17g ", frame_, frame.stamp_s,
                  inner_->base().IsIdle() ? 1 : 0, o.ring_angle_rad);
    char wheels[96];
    std::snprintf(wheels, sizeof(wheels), " %.17g %.17g ", o.left_wheel_m, o.right_wheel_m);
    rows_ << head << internal::FormatPose(o.X_WB) << wheels << internal::FormatPose(inner_->X_BC())
          << " " << internal::FormatPose(inner_->TrueX_WO()) << " "
          << internal::FormatPose(inner_->TrueX_WB()) << "\n"
          << std::flush;
    return frame;
  }
  void Execute(const RingAction& a) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%d %.17g %.17g %.17g\n", frame_, a.target_angle_rad,
                  a.linear_speed_mps, a.turn_rate_radps);
    commands_ << buf << std::flush;
    inner_->base().Execute(a);
  }
  Backend& inner() { return *inner_; }
  const Backend& inner() const { return *inner_; }

 private:
  BackendKind DoKind() const override { return inner_->kind(); }
  StereoCamera& DoCamera() override { return camera_; }
  MobileBase& DoBase() override { return base_; }
  const Clock& DoClock() const override { return inner_->clock(); }
  Eigen::Isometry3d DoX_BC() const override { return inner_->X_BC(); }
  std::optional<Eigen::Isometry3d> DoTrueX_WO() const override { return inner_->TrueX_WO(); }
  std::optional<Eigen::Isometry3d> DoTrueX_WB() const override { return inner_->TrueX_WB(); }

  std::unique_ptr<Backend> inner_;
  std::string dir_;
  RecordingCamera camera_;
  RecordingBase base_;
  std::ofstream rows_;
  std::ofstream commands_;
  int frame_ = -1;
};

StereoFrame RecordingCamera::DoGrab() { return owner_.Grab(); }
const StereoCalibration& RecordingCamera::DoCalibration() const {
  return owner_.inner().camera().calibration();
}
void RecordingBase::DoExecute(const RingAction& action) { owner_.Execute(action); }
bool RecordingBase::DoIsIdle() const { return owner_.inner().base().IsIdle(); }
Odometry RecordingBase::DoGetOdometry() const { return owner_.inner().base().GetOdometry(); }
void RecordingBase::DoStop() noexcept { owner_.inner().base().Stop(); }
std::optional<std::string> RecordingBase::DoFaultMessage() const {
  return owner_.inner().base().fault_message();
}

}  // namespace

std::unique_ptr<Backend> MakeRecordingBackend(std::unique_ptr<Backend> inner,
                                              const std::string& dir) {
  return std::make_unique<RecordingBackend>(std::move(inner), dir);
}

}  // namespace nbv
