#include "nbv/core/ring_training_stage.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/ring_geometry.h"
#include "nbv/core/pose6.h"
#include "nbv/core/ring_follower.h"

namespace nbv {

void RingTrainingStageOptions::Validate() const {
  ThrowUnlessInBounds(*this, "RingTrainingStageOptions.");
}

void CheckRingTrainingView(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_BC,
                           const RingTrainingStageOptions& options) {
  const Eigen::Vector3d p = X_WC.translation();
  const double theta = std::atan2(p.y(), p.x());
  const Eigen::Vector3d reach = (RingBasePose(theta, options.ring_radius_m) * X_BC).translation();
  if ((reach - p).norm() <= options.max_view_offset_m) return;
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "ring training: the view from camera position ("
     << p.x() << ", " << p.y() << ", " << p.z() << ") m is " << (reach - p).norm()
     << " m from where the robot on the ring of radius " << options.ring_radius_m
     << " m puts its camera at that angle (" << reach.x() << ", " << reach.y() << ", "
     << reach.z() << "); allowed " << options.max_view_offset_m
     << " m. Train from views the ring reaches: training.distances_m: ["
     << std::hypot(reach.x(), reach.y())
     << "] and training.heights_m: [the camera's height above the object's frame]";
  throw std::invalid_argument(os.str());
}

namespace {

class RingTrainingStage final : public TrainingStage {
 public:
  RingTrainingStage(Backend& backend, const RingTrainingStageOptions& options,
                    OperatorPrompt prompt)
      : backend_(backend), options_(options), prompt_(std::move(prompt)) {
    options_.Validate();
    if (!prompt_) throw std::invalid_argument("MakeRingTrainingStage: no operator prompt");
  }

 private:
  void DoShowModel(int model_index, const Eigen::Isometry3d& X_WO) override {
    const Pose6 pose = Pose6::FromIsometry(X_WO);
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << "place model " << model_index + 1;
    if (model_index >= 0 && model_index < static_cast<int>(options_.model_names.size())) {
      os << " ('" << options_.model_names[model_index] << "')";
    }
    os << " with its frame O at (" << pose.x << ", " << pose.y << ", " << pose.z
       << ") m and yaw " << pose.gamma << " rad (its +x axis towards ring angle "
       << pose.gamma << "), the ring centre being (0, 0)";
    prompt_(os.str());
  }

  Eigen::Isometry3d DoMoveCameraTo(const Eigen::Isometry3d& X_WC) override {
    MobileBase& base = backend_.base();
    CheckRingTrainingView(X_WC, backend_.X_BC(), options_);
    const double theta = std::atan2(X_WC.translation().y(), X_WC.translation().x());
    try {
      const Odometry start = base.GetOdometry();
      const double delta = AngleDifference(theta, start.ring_angle_rad);
      if (std::abs(delta) > 1e-3) {
        const RingAction action =
            MakeRingAction(start.ring_angle_rad, start.ring_angle_rad + delta, options_.speed_mps,
                           options_.ring_radius_m);
        base.Execute(action);
        const double nominal_s = std::abs(delta) * options_.ring_radius_m / options_.speed_mps;
        const double deadline = backend_.clock().Now() + options_.timeout_factor * nominal_s + 10.0;
        // Grabbing is what moves a simulated clock on; on hardware it paces the loop.
        while (!base.IsIdle()) {
          backend_.camera().Grab();
          if (backend_.clock().Now() > deadline) {
            std::ostringstream os;
            os << std::fixed << std::setprecision(1)
               << "ring training: the base did not reach ring angle " << action.target_angle_rad
               << " rad within " << options_.timeout_factor * nominal_s + 10.0
               << " s; motors stopped";
            throw std::runtime_error(os.str());
          }
        }
      }
      for (int k = 0; k < options_.settle_frames; ++k) backend_.camera().Grab();
      return base.GetOdometry().X_WB * backend_.X_BC();
    } catch (...) {
      base.Stop();
      throw;
    }
  }

  StereoCamera& DoCamera() override { return backend_.camera(); }

  Backend& backend_;
  RingTrainingStageOptions options_;
  OperatorPrompt prompt_;
};

}  // namespace

std::unique_ptr<TrainingStage> MakeRingTrainingStage(Backend& backend,
                                                     const RingTrainingStageOptions& options,
                                                     OperatorPrompt prompt) {
  return std::make_unique<RingTrainingStage>(backend, options, std::move(prompt));
}

}  // namespace nbv
