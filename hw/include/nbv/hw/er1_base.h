#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "nbv/core/clock.h"
#include "nbv/core/mobile_base.h"
#include "nbv/core/ring_follower.h"
#include "nbv/hw/er1_driver.h"

namespace nbv::hw {

/// The real ER-1 as a MobileBase: its driver, the shared ring follower and the watchdog.
struct Er1BaseOptions {
  Er1Options er1;                   ///< link and robot constants (Player's defaults)
  RingFollowerOptions follower;     ///< ring radius and gains; axle must equal er1's
  double initial_ring_angle_rad = 0.0;  ///< where the base starts on the ring (rad)
  double control_period_s = 0.05;   ///< odometry poll and control step (Player: 50 ms)
  /// The watchdog's bound: after a fault, timeout, exception or SIGINT the stop command
  /// must have gone out within this (s). The watchdog thread checks 200 times a second.
  double stop_deadline_s = 0.1;
  /// Install SIGINT and SIGTERM handlers that stop the motors (one Er1Base at a time).
  bool handle_stop_signals = true;
  /// After stopping on SIGINT / SIGTERM, restore that signal's previous handler and
  /// re-raise it, so the program ends as the user asked (the CLI's StopSignal: a graceful
  /// stop, exit 130 / 143). Tests turn this off.
  bool reraise_stop_signal = true;

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// What the watchdog saw and did about a fault (times on std::chrono::steady_clock).
struct Er1FaultRecord {
  std::string message;                                   ///< names the port and cause
  std::chrono::steady_clock::time_point detected;        ///< when it was noticed
  std::optional<std::chrono::steady_clock::time_point> stop_sent;  ///< stop reached the RCM
};

/// Drives the ER-1 over its serial link. A control thread polls the encoders every
/// control_period_s (Player's odometry: mid-point integration of the wheel travel from
/// X_WB at the initial ring angle), steps the shared RingFollower and commands wheel
/// speeds. Any fault (timeout, short reply, checksum, hang-up, exception in the loop),
/// SIGINT, a stalled control loop or destruction commands the motors to stop at once;
/// a fault is sticky: later Execute() calls throw its message. After a hang-up the
/// watchdog keeps reopening the port and re-sending the stop until it goes through.
/// Its driver installs the process's fatal stop handlers (InstallFatalStopHandlers,
/// nbv/core/emergency_stop.h) and registers the emergency stop, so a failed
/// NBV_DEMAND, std::terminate or a fatal signal (SIGABRT, SIGHUP, SIGSEGV, ...) commands
/// the motors to stop before the process dies. SIGKILL cannot be caught, and the RCM's
/// protocol has no command timeout to set (shared/reference/hardware.md): a killed process
/// leaves the motors at their last velocity.
class Er1Base final : public MobileBase {
 public:
  /// Opens the port and initialises the controller (Player's init). `clock` stamps
  /// odometry (non-owning, must outlive this; nullptr: an internal wall clock).
  /// Throws std::runtime_error naming the port when the device does not answer.
  explicit Er1Base(const Er1BaseOptions& options, const Clock* clock = nullptr);
  ~Er1Base() override;

  /// The sticky fault, if one happened.
  std::optional<Er1FaultRecord> fault() const;
  /// Reports a fault found outside the base (e.g. an exception in the caller's loop):
  /// the motors are stopped now and the base refuses further actions.
  void ReportFault(const std::string& message) noexcept;
  const Er1BaseOptions& options() const { return options_; }

 protected:
  void DoExecute(const RingAction& action) override;
  bool DoIsIdle() const override;
  Odometry DoGetOdometry() const override;
  void DoStop() noexcept override;
  std::optional<std::string> DoFaultMessage() const override;

 private:
  void ControlLoop();
  void WatchdogLoop();
  void StepLocked();
  void IntegrateLocked(const Er1Ticks& ticks);
  void HaltLocked();
  void Fault(const std::string& message) noexcept;
  void RetryStop() noexcept;
  void EmergencyStop(const std::string& cause) noexcept;

  Er1BaseOptions options_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_;
  Er1Driver driver_;

  mutable std::mutex mutex_;  // follower, odometry, flags
  std::condition_variable wake_;
  RingFollower follower_;
  Odometry odometry_;
  Er1Ticks last_ticks_;
  bool busy_ = false;
  std::optional<Er1FaultRecord> fault_;
  bool stop_confirmed_ = true;
  bool quit_ = false;

  std::atomic<std::int64_t> heartbeat_ns_{0};
  std::atomic<bool> fault_flag_{false};
  bool signals_installed_ = false;
  std::thread control_;
  std::thread watchdog_;
};

}  // namespace nbv::hw
