#include "nbv/sim/sim_backend.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>

#include <opencv2/core.hpp>

#include "nbv/core/check.h"
#include "pixel_noise.h"
#include "sim_world.h"

namespace nbv::sim {
namespace {

constexpr double kRobotLength = 0.425, kRobotWidth = 0.25, kRobotHeight = 0.25;

// The static scene every view shares: ground, turntable, object, robot body.
struct Scene {
  int ground = -1, turntable = -1, object = -1, robot = -1;
};

Scene BuildScene(StereoRenderer& renderer, const SimOptions& options) {
  Scene scene;
  const int ground_mesh = renderer.AddGroundPlane(10.0, 0.5, {0.62, 0.60, 0.56}, {0.50, 0.48, 0.45});
  scene.ground = renderer.AddInstance(ground_mesh, Eigen::Isometry3d::Identity(),
                                      SimBackend::kLabelGround);
  const int turntable_mesh =
      renderer.AddCylinder(options.base_radius_m, options.base_height_m, {0.25, 0.25, 0.28});
  scene.turntable = renderer.AddInstance(turntable_mesh, Eigen::Isometry3d::Identity(),
                                         SimBackend::kLabelTurntable);
  const int object_mesh =
      renderer.AddMesh(options.model_set.models[options.true_model_index].mesh_path);
  scene.object = renderer.AddInstance(object_mesh, Eigen::Isometry3d::Identity(),
                                      SimBackend::kLabelObject);
  const int robot_mesh =
      renderer.AddBox({kRobotLength, kRobotWidth, kRobotHeight}, {0.15, 0.15, 0.15});
  scene.robot = renderer.AddInstance(robot_mesh, Eigen::Isometry3d::Identity(),
                                     SimBackend::kLabelRobot);
  return scene;
}

}  // namespace

struct SimBackend::Impl {
  // Forwarding implementations of the core interfaces.
  class Camera final : public StereoCamera {
   public:
    explicit Camera(Impl* impl) : impl_(impl) {}

   private:
    StereoFrame DoGrab() override { return impl_->Grab(); }
    const StereoCalibration& DoCalibration() const override { return impl_->calibration; }
    Impl* impl_;
  };
  class Base final : public MobileBase {
   public:
    explicit Base(Impl* impl) : impl_(impl) {}

   private:
    void DoExecute(const RingAction& action) override { impl_->world->StartAction(action); }
    bool DoIsIdle() const override { return impl_->world->idle(); }
    Odometry DoGetOdometry() const override { return impl_->world->odometry(); }
    void DoStop() noexcept override { impl_->world->StopMotors(); }
    Impl* impl_;
  };
  class SimClock final : public Clock {
   public:
    explicit SimClock(const Impl* impl) : impl_(impl) {}

   private:
    double DoNow() const override { return impl_->world->time_s(); }
    const Impl* impl_;
  };

  explicit Impl(const SimOptions& o)
      : options(o),
        calibration((o.Validate(), o.ResolveCalibration())),
        world(std::make_unique<internal::SimWorld>(o)),
        renderer(std::make_unique<StereoRenderer>(calibration)),
        noise(o.pixel_noise_sigma, o.seed),
        camera(this),
        base(this),
        clock(this) {
    scene = BuildScene(*renderer, options);
    // The robot never sees its own body (the camera sits at its edge).
    renderer->SetInstanceVisible(scene.robot, false);
    steps_per_frame = std::max(
        1LL, static_cast<long long>(std::llround(1.0 / (options.camera_rate_hz *
                                                       options.physics_step_s))));
  }

  void Advance(long long steps) {
    for (long long i = 0; i < steps; ++i) world->Step();
  }

  RenderedStereo RenderNow(const RenderRequest& request = {}) {
    renderer->SetInstancePose(scene.turntable, world->X_WT() * Eigen::Translation3d(
                                                                  0, 0, -options.base_height_m));
    renderer->SetInstancePose(scene.object, world->X_WO());
    renderer->SetInstancePose(scene.robot,
                              world->X_WB() * Eigen::Translation3d(0, 0, 0.01 + kRobotHeight / 2));
    return renderer->Render(world->X_WB() * options.X_BC(), request);
  }

  StereoFrame Grab() {
    {
      const ScopedStageTimer timer(stage_times, "camera/physics");
      Advance(steps_per_frame);
    }
    const ScopedStageTimer timer(stage_times, "camera/render");
    last = RenderNow(RenderRequest{options.render_ground_truth, options.render_ground_truth});
    StereoFrame frame;
    frame.stamp_s = world->time_s();
    std::tie(frame.left, frame.right) = noise.ApplyToPair(last.left, last.right);
    return frame;
  }

  SimOptions options;
  StereoCalibration calibration;
  std::unique_ptr<internal::SimWorld> world;
  std::unique_ptr<StereoRenderer> renderer;
  internal::PixelNoise noise;
  Scene scene;
  long long steps_per_frame = 1;
  RenderedStereo last;
  StageTimes* stage_times = nullptr;
  Camera camera;
  Base base;
  SimClock clock;
};

SimBackend::SimBackend(const SimOptions& options) : impl_(std::make_unique<Impl>(options)) {}
SimBackend::~SimBackend() = default;

void SimBackend::Advance(double duration_s) {
  if (!(duration_s >= 0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("SimBackend::Advance: duration " + std::to_string(duration_s) +
                                " s must be >= 0 and finite");
  }
  impl_->Advance(std::llround(duration_s / impl_->options.physics_step_s));
}

const RenderedStereo& SimBackend::last_render() const { return impl_->last; }
RenderedStereo SimBackend::RenderNow() { return impl_->RenderNow(); }
Eigen::Isometry3d SimBackend::TrueX_WT() const { return impl_->world->X_WT(); }
Eigen::Isometry3d SimBackend::TrueX_WC() const {
  return impl_->world->X_WB() * impl_->options.X_BC();
}
void SimBackend::set_stage_times(StageTimes* times) { impl_->stage_times = times; }
long long SimBackend::steps() const { return impl_->world->steps(); }
const SimOptions& SimBackend::options() const { return impl_->options; }
StereoCamera& SimBackend::DoCamera() { return impl_->camera; }
MobileBase& SimBackend::DoBase() { return impl_->base; }
const Clock& SimBackend::DoClock() const { return impl_->clock; }
Eigen::Isometry3d SimBackend::DoX_BC() const { return impl_->options.X_BC(); }
std::optional<Eigen::Isometry3d> SimBackend::DoTrueX_WO() const { return impl_->world->X_WO(); }
std::optional<Eigen::Isometry3d> SimBackend::DoTrueX_WB() const { return impl_->world->X_WB(); }

std::unique_ptr<Backend> MakeSimBackend(const SimOptions& options) {
  return std::make_unique<SimBackend>(options);
}

namespace {

class SimTrainingStage final : public TrainingStage {
 public:
  explicit SimTrainingStage(const SimOptions& options)
      : options_((ValidateTraining(options), options)),
        calibration_(options.ResolveCalibration()),
        renderer_(calibration_),
        noise_(options.pixel_noise_sigma, options.seed),
        camera_(this) {
    if (options.training_ground_plane) {
      const int ground_mesh =
          renderer_.AddGroundPlane(10.0, 0.5, {0.62, 0.60, 0.56}, {0.50, 0.48, 0.45});
      renderer_.AddInstance(ground_mesh, Eigen::Isometry3d::Identity(),
                            SimBackend::kLabelGround);
    }
    for (const ModelSpec& model : options.model_set.models) {
      const int mesh = renderer_.AddMesh(model.mesh_path);
      const int instance =
          renderer_.AddInstance(mesh, Eigen::Isometry3d::Identity(), SimBackend::kLabelObject);
      renderer_.SetInstanceVisible(instance, false);
      models_.push_back(instance);
    }
  }

 private:
  static void ValidateTraining(const SimOptions& options) {
    options.model_set.Validate();
    if (options.calibration.size.area() > 0) options.calibration.Validate();
    if (!(options.pixel_noise_sigma >= 0)) {
      throw std::invalid_argument("SimOptions: pixel_noise_sigma = " +
                                  std::to_string(options.pixel_noise_sigma) + ", must be >= 0");
    }
    if (!(options.camera_rate_hz > 0)) {
      throw std::invalid_argument("SimOptions: camera_rate_hz = " +
                                  std::to_string(options.camera_rate_hz) + ", must be > 0");
    }
  }

  class Camera final : public StereoCamera {
   public:
    explicit Camera(SimTrainingStage* stage) : stage_(stage) {}

   private:
    StereoFrame DoGrab() override { return stage_->Grab(); }
    const StereoCalibration& DoCalibration() const override { return stage_->calibration_; }
    SimTrainingStage* stage_;
  };

  void DoShowModel(int model_index, const Eigen::Isometry3d& X_WO) override {
    if (model_index < 0 || model_index >= static_cast<int>(models_.size())) {
      throw std::invalid_argument("SimTrainingStage::ShowModel: model index " +
                                  std::to_string(model_index) + " is outside [0, " +
                                  std::to_string(models_.size()) + ")");
    }
    for (size_t i = 0; i < models_.size(); ++i) {
      renderer_.SetInstanceVisible(models_[i], static_cast<int>(i) == model_index);
    }
    renderer_.SetInstancePose(models_[model_index], X_WO);
  }
  Eigen::Isometry3d DoMoveCameraTo(const Eigen::Isometry3d& X_WC) override {
    if (!X_WC.matrix().allFinite()) {
      throw std::invalid_argument("SimTrainingStage::MoveCameraTo: X_WC is not finite");
    }
    X_WC_ = X_WC;
    return X_WC_;
  }
  StereoCamera& DoCamera() override { return camera_; }

  StereoFrame Grab() {
    const RenderedStereo r = renderer_.Render(X_WC_, RenderRequest{false, false});
    StereoFrame frame;
    frame.stamp_s = static_cast<double>(frames_++) / options_.camera_rate_hz;
    std::tie(frame.left, frame.right) = noise_.ApplyToPair(r.left, r.right);
    return frame;
  }

  SimOptions options_;
  StereoCalibration calibration_;
  StereoRenderer renderer_;
  internal::PixelNoise noise_;
  Camera camera_;
  std::vector<int> models_;
  Eigen::Isometry3d X_WC_ = Eigen::Isometry3d::Identity();
  long long frames_ = 0;
};

}  // namespace

std::unique_ptr<TrainingStage> MakeSimTrainingStage(const SimOptions& options) {
  return std::make_unique<SimTrainingStage>(options);
}

}  // namespace nbv::sim
