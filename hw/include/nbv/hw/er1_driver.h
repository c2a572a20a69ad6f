#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <limits>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "nbv/core/emergency_stop.h"
#include "nbv/core/name_value.h"
#include "nbv/hw/er1_protocol.h"
#include "nbv/hw/serial_port.h"
#include "nbv/hw/stop_guardian.h"

namespace nbv::hw {

/// Robot constants and link settings of an ER-1 (the config's `hw:` section). Defaults are
/// Player's er1 driver values (shared/reference/hardware.md).
struct Er1Options {
  SerialPortOptions serial;            ///< port (/dev/ttyUSB0), 230400 baud, DTR toggle
  double metres_per_tick = 5.8351e-6;  ///< wheel travel per encoder tick (older: 6.028e-6, 5.7e-6)
  double axle_length_m = 0.38;         ///< wheel separation (m)
  double wheel_radius_m = 0.055;       ///< (m), informational
  double max_wheel_speed_mps = 0.5;    ///< commands are scaled down to this (m/s)
  int left_sign = -1;                  ///< axis 0 direction (Player: -1, the left motor is mirrored)
  int right_sign = 1;                  ///< axis 1 direction
  /// A reply not complete after this is a fault (s): the upper bound of the adaptive
  /// timeout below, and the timeout until enough round trips were measured.
  double reply_timeout_s = 0.1;
  /// Adaptive reply timeout: once 32 exchanges succeeded, a reply is awaited
  /// min(reply_timeout_s, max(reply_timeout_floor_s, reply_timeout_rtt_factor x the 99th
  /// percentile of the last 256 measured round trips)), so a dropped byte or a stalled
  /// controller is noticed in tens of ms, not after the generous fixed bound. A floor equal
  /// to reply_timeout_s turns adaptation off.
  double reply_timeout_floor_s = 0.03;
  double reply_timeout_rtt_factor = 4.0;
  bool read_position_twice = true;     ///< Player discards the first position reply
  bool use_actual_position = false;    ///< GETACTUALPOS instead of Player's GETCMDPOS
  std::int32_t motor_command = 0x6590; ///< SETMOTORCMD when starting to drive (Player)
  std::int32_t acceleration = 0x7E;    ///< SETACCEL when driving (Player)
  /// Keep a StopGuardian child process that writes the stop packets when this process is
  /// killed (SIGKILL) while the port is open: the RCM has no command timeout of its own.
  bool stop_guardian = true;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(serial));
    a->Visit(NBV_NVP(metres_per_tick), Bounds{1e-9, 1e-3});
    a->Visit(NBV_NVP(axle_length_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(wheel_radius_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(max_wheel_speed_mps), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(left_sign), Bounds{-1, 1});
    a->Visit(NBV_NVP(right_sign), Bounds{-1, 1});
    a->Visit(NBV_NVP(reply_timeout_s), Bounds{1e-3, 5.0});
    a->Visit(NBV_NVP(reply_timeout_floor_s), Bounds{1e-3, 5.0});
    a->Visit(NBV_NVP(reply_timeout_rtt_factor), Bounds{1.0, 100.0});
    a->Visit(NBV_NVP(read_position_twice));
    a->Visit(NBV_NVP(use_actual_position));
    a->Visit(NBV_NVP(motor_command), Bounds{0, 0xFFFF});
    a->Visit(NBV_NVP(acceleration), Bounds{0, std::numeric_limits<std::int32_t>::max()});
    a->Visit(NBV_NVP(stop_guardian));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists, a sign other than +1 or -1, or a speed SETVEL cannot carry.
  void Validate() const;
};

/// Signed encoder counts of both wheels, + forward (axis signs applied).
struct Er1Ticks {
  std::int32_t left = 0;
  std::int32_t right = 0;
};

/// The Robot Control Module protocol over a serial port: one command, one reply, its
/// checksum verified; the two axes' position reads and UPDATEs go out as pairs in one
/// write (answered in order), so that they are of one instant. Every public method is thread-safe (one mutex per driver) and
/// throws Er1Error naming the port and command on a timeout, short reply, bad checksum
/// or hang-up. Before each command stale input is discarded, so a late or partial reply
/// never shifts later replies.
///
/// While a driver lives it is registered with the process-wide emergency stop
/// (nbv/core/emergency_stop.h; its constructor calls InstallFatalStopHandlers): when the
/// process dies (failed NBV_DEMAND, std::terminate, a fatal signal) the action latches
/// InhibitMotion and
/// writes the pre-encoded SETVEL 0 + UPDATE of both axes to the port with one write(2),
/// without the driver's lock and without waiting for replies. With
/// Er1Options::stop_guardian a StopGuardian child writes the same bytes if the process is
/// killed outright (re-forked on Reconnect, for the new descriptor).
class Er1Driver {
 public:
  /// Opens the port (std::runtime_error naming it when it cannot be opened).
  explicit Er1Driver(const Er1Options& options);

  /// Player's init: GETVERSION per axis, then per axis RESET, SETMOTORCMD 0,
  /// SETLIMITSWITCHMODE 0, SETPROFILEMODE 1, SETVEL 0, SETACCEL 0, SETDECEL 0, then UPDATE
  /// both. Returns the version word of axis 0.
  std::int32_t Initialize();
  /// Commands wheel speeds (m/s, + forward), scaled together so neither exceeds
  /// max_wheel_speed_mps: per axis GETEVENTSTATUS, RESETEVENTSTATUS, (when starting from
  /// rest SETMOTORCMD and SETPROFILEMODE 1), SETVEL speed/metres_per_tick*sign, SETACCEL,
  /// then UPDATE both (Player's SetVelocity), the two UPDATEs in one write so that the
  /// wheels change speed together. After a late reply (which stopped both) the sequence is
  /// sent once more; the UPDATEs only when no late reply came in between.
  void SetWheelSpeeds(double left_mps, double right_mps);
  /// Latches a safety stop: from now on SetWheelSpeeds refuses non-zero speeds (throws
  /// Er1Error(kProtocol)). Checked under the driver's lock, so a watchdog that calls this
  /// and then StopNoThrow() cannot be overtaken by a control step already in flight.
  void InhibitMotion() { inhibited_ = true; }
  bool motion_inhibited() const { return inhibited_; }
  /// Player's stop: per axis RESETEVENTSTATUS, SETVEL 0, UPDATE, RESET. Throws on failure.
  void Stop();
  /// Best-effort stop that never throws: sends SETVEL 0 and UPDATE to both axes first (so a
  /// failure on one axis still stops the other), then RESET; returns "" on success or the
  /// errors joined. After the first timeout the remaining commands are sent without
  /// waiting out the reply timeout, so a hung controller receives the whole stop at once.
  std::string StopNoThrow() noexcept;
  /// Encoder positions (GETCMDPOS, or GETACTUALPOS), read twice as Player does; both
  /// axes' commands in one write each time, so that the two positions are of one instant.
  Er1Ticks ReadTicks();
  /// One raw exchange.
  Er1Reply Transact(const Er1Command& command);
  /// Reopens the port after a hang-up (a re-plugged USB adapter).
  void Reconnect();

  /// The SETVEL argument for a wheel speed on `axis_sign` (Player: speed / metres_per_tick).
  std::int32_t VelocityUnits(double speed_mps, int axis_sign) const;
  const Er1Options& options() const { return options_; }
  int dtr_failures() const;
  /// The reply timeout the next exchange will use (s): reply_timeout_s until 32 round
  /// trips were measured, then the adaptive one (Er1Options::reply_timeout_floor_s).
  double reply_timeout_now_s() const;
  /// Replies that missed the adaptive deadline but arrived by reply_timeout_s. At the
  /// deadline the driver writes the emergency stop packets at once (motors stopped, as for
  /// a fault); if this command's reply and the four stop replies then all arrive by the
  /// bound, the exchange succeeds (a scheduling hiccup, not a fault) and the next
  /// SetWheelSpeeds restarts the motors; otherwise it is the fault it looked like.
  int late_replies() const;
  /// The bytes the emergency stop writes: SETVEL 0, UPDATE on the left axis, then on the
  /// right (4 packets, 24 bytes).
  static std::array<std::uint8_t, 24> EmergencyStopBytes();

 private:
  static void EmergencyStopAction(void* driver) noexcept;
  // Points the emergency stop (and a new StopGuardian, if enabled) at the open port's fd.
  void ArmEmergencyStop();

  Er1Reply TransactLocked(const Er1Command& command, double timeout_s = -1.0);
  // Writes `commands` at once and reads their replies in order: they take effect together.
  std::vector<Er1Reply> TransactLocked(std::span<const Er1Command> commands,
                                       double timeout_s = -1.0);
  double ReplyTimeoutLocked() const;
  void RecordRoundTripLocked(double seconds);

  Er1Options options_;
  mutable std::mutex mutex_;
  std::unique_ptr<SerialPort> port_;
  bool stopped_ = true;
  std::atomic<bool> inhibited_{false};
  // The last SETVEL argument sent to the left and the right axis (TransactLocked).
  std::array<std::int32_t, 2> sent_velocity_{};
  static constexpr std::size_t kRoundTrips = 256;  // window of the round-trip quantile
  static constexpr std::size_t kMinRoundTrips = 32;
  std::array<double, kRoundTrips> round_trips_s_{};
  std::size_t round_trip_count_ = 0;  // total measured (the window holds the last 256)
  double adaptive_timeout_s_ = 0.0;   // recomputed after each measured round trip
  int late_replies_ = 0;
  static constexpr std::size_t kStopReplyBytes = 8;  // 4 stop packets, 2-byte replies
  const std::array<std::uint8_t, 24> emergency_bytes_ = EmergencyStopBytes();
  std::atomic<int> emergency_fd_{-1};  // the port's fd, -1 while it is being reopened
  std::unique_ptr<StopGuardian> guardian_;  // for the current fd
  EmergencyStopRegistration emergency_{&EmergencyStopAction, this};  // last: unregistered first
};

}  // namespace nbv::hw
