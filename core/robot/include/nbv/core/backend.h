#pragma once

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "nbv/core/clock.h"
#include "nbv/core/mobile_base.h"
#include "nbv/core/stereo_camera.h"

namespace nbv {

/// The kinds of backend a config can name.
enum class BackendKind { kSim, kHw, kReplay };

/// "sim", "hw" or "replay".
std::string ToString(BackendKind kind);
/// Parses "sim", "hw" or "replay"; throws std::invalid_argument naming the value otherwise.
BackendKind ParseBackendKind(const std::string& text);

/// One robot with its camera and clock. The Agent talks only to this interface, so the
/// same loop runs in simulation, on hardware and on a recording. Created by a factory
/// (`sim::MakeSimBackend`, `hw::MakeHwBackend`, `MakeReplayBackend` in recording.h).
class Backend {
 public:
  virtual ~Backend() = default;
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  BackendKind kind() const { return DoKind(); }
  StereoCamera& camera() { return DoCamera(); }
  MobileBase& base() { return DoBase(); }
  const Clock& clock() const { return DoClock(); }

  /// X_BC: the left camera's optical frame C in the base frame B (fixed mount).
  Eigen::Isometry3d X_BC() const { return DoX_BC(); }

  /// Ground truth for evaluation, where the backend knows it (the simulator does,
  /// hardware does not): the object frame O in W, and the base B in W.
  std::optional<Eigen::Isometry3d> TrueX_WO() const { return DoTrueX_WO(); }
  std::optional<Eigen::Isometry3d> TrueX_WB() const { return DoTrueX_WB(); }

 protected:
  Backend() = default;
  virtual BackendKind DoKind() const = 0;
  virtual StereoCamera& DoCamera() = 0;
  virtual MobileBase& DoBase() = 0;
  virtual const Clock& DoClock() const = 0;
  virtual Eigen::Isometry3d DoX_BC() const = 0;
  virtual std::optional<Eigen::Isometry3d> DoTrueX_WO() const { return std::nullopt; }
  virtual std::optional<Eigen::Isometry3d> DoTrueX_WB() const { return std::nullopt; }
};

}  // namespace nbv
