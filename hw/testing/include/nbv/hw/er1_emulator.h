#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/hw/er1_protocol.h"

namespace nbv::hw {

/// Behaviour of the emulated Robot Control Module.
struct Er1EmulatorOptions {
  /// Encoder ticks per second per unit of SETVEL argument. 1 makes SETVEL = ticks/s, the
  /// scaling Player's driver assumes (wheel speed = SETVEL * metres_per_tick).
  double ticks_per_s_per_velocity_unit = 1.0;
  std::int32_t version_word = 0x00020105;  ///< GETVERSION reply
  /// A partial command older than this is discarded (the PMD chip's packet timeout), s.
  double inter_byte_timeout_s = 0.02;
  /// Each reply is sent this long after its command was parsed (a slow link or USB
  /// adapter latency), s; commands that follow are parsed meanwhile.
  double reply_delay_s = 0.0;
  /// RESET zeroes the positions (PMD power-up state), as a real Navigator does.
  bool reset_clears_position = true;
  /// The emulated robot's geometry, for its true planar pose (the ground truth a test
  /// compares odometry with, or renders the camera from): wheel travel per tick, axle,
  /// axis signs (as Er1Options), and where the base starts.
  double metres_per_tick = 5.8351e-6;
  double axle_length_m = 0.38;
  int left_sign = -1;
  int right_sign = 1;
  Eigen::Isometry3d initial_X_WB = Eigen::Isometry3d::Identity();
};

/// An ER-1 Robot Control Module on a pseudo-terminal (posix_openpt), for tests: it speaks
/// the packet protocol (checksums verified on commands, valid checksums on replies),
/// latches SETVEL into the active velocity on UPDATE, integrates positions from the active
/// velocities in wall time, and can inject faults. The port is a symlink in a private
/// temporary directory pointing at the pty slave, so a "re-plugged" device gets the same
/// path. Runs its own thread; all methods are thread-safe.
class Er1Emulator {
 public:
  struct Axis {
    std::int32_t pending_velocity = 0;  ///< last SETVEL (not yet UPDATEd)
    std::int32_t active_velocity = 0;   ///< velocity being executed (SETVEL units)
    double position_ticks = 0.0;        ///< integrated commanded position (RESET may zero it)
    double odometer_ticks = 0.0;        ///< the same integral, never reset (ground truth)
    std::int32_t motor_command = 0;
    std::int32_t profile_mode = 0;
    std::int32_t acceleration = 0;
    int resets = 0;
  };
  struct LoggedCommand {
    std::chrono::steady_clock::time_point received;
    Er1Command command;
  };

  explicit Er1Emulator(const Er1EmulatorOptions& options = {});
  ~Er1Emulator();
  Er1Emulator(const Er1Emulator&) = delete;
  Er1Emulator& operator=(const Er1Emulator&) = delete;

  /// The path to give the driver (a symlink to the pty slave).
  const std::string& port_path() const { return link_path_; }

  /// Axis 0 (left) or 1 (right), positions integrated up to now.
  Axis axis(int index) const;
  /// Integer position as GETCMDPOS reports it.
  std::int32_t position(int index) const;
  /// The base's true pose: the wheel speeds integrated exactly (arcs between commands).
  Eigen::Isometry3d true_X_WB() const;
  /// Both active velocities are zero.
  bool motors_stopped() const;
  /// When the motors last went from moving to stopped (UPDATE latching zero velocity on
  /// the second axis), if they ever did.
  std::optional<std::chrono::steady_clock::time_point> stopped_at() const;
  /// Every valid command received, in order.
  std::vector<LoggedCommand> log() const;
  /// Command packets rejected for a bad checksum or framing.
  int rejected_packets() const;
  /// When an injected fault last took effect on the wire (a reply byte dropped, a reply
  /// corrupted, a command byte lost, a stall or hang-up begun), if one did: the moment the
  /// fault happens, as opposed to when it was requested.
  std::optional<std::chrono::steady_clock::time_point> fault_applied_at() const;

  // Fault injection.
  /// Drops the last `count` bytes of the next replies (a reply comes back short).
  void DropReplyBytes(int count);
  /// Loses the next `count` bytes the driver sends (a command arrives mangled: the RCM
  /// discards it and never replies).
  void DropCommandBytes(int count);
  /// Corrupts the checksum byte of the next `count` replies.
  void CorruptReplies(int count);
  /// Stops reading and replying for `seconds`; commands sent meanwhile are executed
  /// afterwards (they wait in the pty buffer).
  void Stall(double seconds);
  /// Hangs up: closes the pty master (the driver's reads and writes fail with EIO) and
  /// removes the port symlink. With `replug_after_s` >= 0 a new pty appears at the same
  /// path after that delay, the motor state kept (the RCM stayed powered).
  void Disconnect(double replug_after_s = -1.0);

 private:
  void OpenPty();
  void ClosePty() noexcept;
  void Run();
  void Integrate(std::chrono::steady_clock::time_point now) const;
  std::vector<std::uint8_t> Handle(const Er1Command& command);
  void SendReply(std::vector<std::uint8_t> reply);
  void WriteDueReplies(std::chrono::steady_clock::time_point now);

  Er1EmulatorOptions options_;
  std::string dir_;
  std::string link_path_;
  int master_fd_ = -1;
  int slave_keepalive_fd_ = -1;

  mutable std::mutex mutex_;
  mutable Axis axes_[2];
  mutable std::chrono::steady_clock::time_point last_integration_;
  mutable Eigen::Vector3d pose_xy_yaw_ = Eigen::Vector3d::Zero();
  std::optional<std::chrono::steady_clock::time_point> stopped_at_;
  std::optional<std::chrono::steady_clock::time_point> fault_applied_at_;
  std::vector<LoggedCommand> log_;
  /// Replies waiting out reply_delay_s, in order: when each is due, and its bytes (Run's
  /// thread only).
  std::deque<std::pair<std::chrono::steady_clock::time_point, std::vector<std::uint8_t>>> outgoing_;
  int rejected_ = 0;
  int drop_bytes_ = 0;
  int drop_command_bytes_ = 0;
  int corrupt_replies_ = 0;
  std::chrono::steady_clock::time_point stall_until_;
  bool disconnect_requested_ = false;
  double replug_after_s_ = -1.0;

  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace nbv::hw
