#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "nbv/core/backend.h"
#include "nbv/core/name_value.h"
#include "nbv/core/training_stage.h"

namespace nbv {

/// How a robot confined to the ring trains (paper Sec. IV-A, on hardware): an operator
/// places each model at the ring centre, the robot drives to the ring angle of every
/// training viewpoint and looks.
struct RingTrainingStageOptions {
  double ring_radius_m = 1.0;  ///< the ring the base follows (m), > 0, about W's origin
  double speed_mps = 0.15;     ///< |speed| along the ring while training (m/s), > 0
  /// Frames grabbed after the base reports idle, before the training view: the camera's
  /// exposure and any wobble settle, >= 0.
  int settle_frames = 3;
  /// A requested camera position farther than this from the camera pose the ring allows
  /// (the base at the requested position's ring angle) is an error (m), > 0: the training
  /// viewpoints must be ones the robot can reach.
  double max_view_offset_m = 0.05;
  /// Give up (stop the motors, throw) when a drive takes longer than this multiple of its
  /// nominal duration plus 10 s on the backend's clock, >= 1.
  double timeout_factor = 3.0;
  /// Names of the models by index, for the operator's instructions (may be empty).
  std::vector<std::string> model_names;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(ring_radius_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(speed_mps), Bounds{0.01, 0.5});
    a->Visit(NBV_NVP(settle_frames), Bounds{0, 1000});
    a->Visit(NBV_NVP(max_view_offset_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(timeout_factor), Bounds{1.0, 1e6});
    a->Visit(NBV_NVP(model_names));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists.
  void Validate() const;
};

/// Throws std::invalid_argument (naming both positions and the training keys to set) when
/// a camera at X_WC is farther than options.max_view_offset_m from where the base at that
/// position's ring angle puts a camera mounted at X_BC. MoveCameraTo checks every view with
/// it; a caller can check all views before the operator places the first model.
void CheckRingTrainingView(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_BC,
                           const RingTrainingStageOptions& options);

/// Tells the operator what to do and returns when it is done (e.g. prints the instruction
/// and waits for Enter). It may throw to abort training.
using OperatorPrompt = std::function<void(const std::string& instruction)>;

/// A TrainingStage on any Backend with a ring-following base: ShowModel asks the operator
/// (through `prompt`) to place the model with O at X_WO; MoveCameraTo drives the base to
/// the ring angle of the requested camera position by the shorter way, grabbing frames
/// while it drives (which is what advances a simulated clock) until the base is idle, then
/// settle_frames more, and returns the camera pose from odometry (X_WB X_BC). Throws
/// std::invalid_argument when the requested view is not one the ring allows (naming both
/// positions and what to set), std::runtime_error (after stopping the motors) on a drive
/// that does not finish in time or a base fault. Keeps a reference to `backend`.
std::unique_ptr<TrainingStage> MakeRingTrainingStage(Backend& backend,
                                                     const RingTrainingStageOptions& options,
                                                     OperatorPrompt prompt);

}  // namespace nbv
