#pragma once

#include <optional>
#include <string>

#include "nbv/core/odometry.h"
#include "nbv/core/ring_action.h"

namespace nbv {

/// A mobile robot the agent moves: the simulated ER-1 or the real one.
/// Base frame B: origin between the wheels on the ground, x forward, z up.
class MobileBase {
 public:
  virtual ~MobileBase() = default;
  MobileBase(const MobileBase&) = delete;
  MobileBase& operator=(const MobileBase&) = delete;

  /// Starts executing `action`; returns at once. Throws std::invalid_argument for a
  /// non-finite action, std::runtime_error (naming the device) when the base faults.
  void Execute(const RingAction& action);
  /// True when no action is in progress (the last one finished or was stopped).
  bool IsIdle() const { return DoIsIdle(); }
  /// The base's own estimate of where it is.
  Odometry GetOdometry() const { return DoGetOdometry(); }
  /// Stops the motors now. Never throws: it is what runs on every fault path.
  void Stop() noexcept { DoStop(); }
  /// The message of the fault that stopped the base for good (a hardware base's sticky
  /// fault: it refuses every later action), if one happened; a run ends on it even when the
  /// agent would not move again. Simulated and replayed bases never fault.
  std::optional<std::string> fault_message() const { return DoFaultMessage(); }

 protected:
  MobileBase() = default;
  virtual void DoExecute(const RingAction& action) = 0;
  virtual bool DoIsIdle() const = 0;
  virtual Odometry DoGetOdometry() const = 0;
  virtual void DoStop() noexcept = 0;
  virtual std::optional<std::string> DoFaultMessage() const { return std::nullopt; }
};

/// Stops the motors of `base` on every way out of a scope, an exception included.
class StopMotorsOnExit {
 public:
  explicit StopMotorsOnExit(MobileBase& base) : base_(base) {}
  ~StopMotorsOnExit() { base_.Stop(); }
  StopMotorsOnExit(const StopMotorsOnExit&) = delete;
  StopMotorsOnExit& operator=(const StopMotorsOnExit&) = delete;

 private:
  MobileBase& base_;
};

}  // namespace nbv
