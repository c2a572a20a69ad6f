#include "nbv/hw/er1_driver.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <sstream>

#include "nbv/core/bounds_check.h"

namespace nbv::hw {
namespace {

[[noreturn]] void BadDriverOption(const std::string& field, double value,
                                  const std::string& allowed) {
  std::ostringstream os;
  os << "hw.er1." << field << " = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

void Er1Options::Validate() const {
  serial.Validate();
  ThrowUnlessInBounds(*this, "hw.er1.");
  if (left_sign != 1 && left_sign != -1) {
    BadDriverOption("left_sign", left_sign, "must be +1 or -1");
  }
  if (right_sign != 1 && right_sign != -1) {
    BadDriverOption("right_sign", right_sign, "must be +1 or -1");
  }
  if (max_wheel_speed_mps / metres_per_tick > 2.0e9) {
    BadDriverOption("max_wheel_speed_mps", max_wheel_speed_mps,
                    "overflows SETVEL's 32-bit argument");
  }
}

Er1Driver::Er1Driver(const Er1Options& options) : options_(options) {
  options_.Validate();
  InstallFatalStopHandlers();
  port_ = std::make_unique<SerialPort>(options_.serial);
  ArmEmergencyStop();
}

void Er1Driver::ArmEmergencyStop() {
  emergency_fd_.store(port_->fd());
  if (options_.stop_guardian) guardian_ = std::make_unique<StopGuardian>(port_->fd(), emergency_bytes_);
}

std::array<std::uint8_t, 24> Er1Driver::EmergencyStopBytes() {
  std::array<std::uint8_t, 24> bytes{};
  std::size_t n = 0;
  for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) {
    for (const Er1Command& c : {Er1Command{axis, Er1Opcode::kSetVel, 0},
                                Er1Command{axis, Er1Opcode::kUpdate, 0}}) {
      for (std::uint8_t b : EncodeEr1Command(c)) bytes.at(n++) = b;
    }
  }
  if (n != bytes.size()) throw std::logic_error("ER-1 emergency stop: packet size changed");
  return bytes;
}

// Runs inside signal handlers: lock-free atomics and write(2) only.
void Er1Driver::EmergencyStopAction(void* driver) noexcept {
  auto* self = static_cast<Er1Driver*>(driver);
  self->inhibited_.store(true);
  const int fd = self->emergency_fd_.load();
  if (fd < 0) return;
  const std::uint8_t* data = self->emergency_bytes_.data();
  std::size_t left = self->emergency_bytes_.size();
  for (int attempt = 0; left > 0 && attempt < 1000; ++attempt) {
    const ssize_t n = ::write(fd, data, left);
    if (n > 0) {
      data += n;
      left -= static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return;  // hung up: nothing can carry the stop
    }
  }
}

int Er1Driver::dtr_failures() const {
  std::lock_guard lock(mutex_);
  return port_->dtr_failures();
}

Er1Reply Er1Driver::Transact(const Er1Command& command) {
  std::lock_guard lock(mutex_);
  return TransactLocked(command);
}

double Er1Driver::reply_timeout_now_s() const {
  std::lock_guard lock(mutex_);
  return ReplyTimeoutLocked();
}

double Er1Driver::ReplyTimeoutLocked() const {
  return round_trip_count_ < kMinRoundTrips ? options_.reply_timeout_s : adaptive_timeout_s_;
}

void Er1Driver::RecordRoundTripLocked(double seconds) {
  round_trips_s_[round_trip_count_ % kRoundTrips] = seconds;
  ++round_trip_count_;
  const std::size_t n = std::min(round_trip_count_, kRoundTrips);
  std::array<double, kRoundTrips> sorted = round_trips_s_;
  const auto q = sorted.begin() + static_cast<std::ptrdiff_t>((n - 1) * 99 / 100);
  std::nth_element(sorted.begin(), q, sorted.begin() + static_cast<std::ptrdiff_t>(n));
  adaptive_timeout_s_ =
      std::min(options_.reply_timeout_s,
               std::max(options_.reply_timeout_floor_s, options_.reply_timeout_rtt_factor * *q));
}

Er1Reply Er1Driver::TransactLocked(const Er1Command& command, double timeout_s) {
  return TransactLocked(std::span<const Er1Command>(&command, 1), timeout_s).front();
}

std::vector<Er1Reply> Er1Driver::TransactLocked(std::span<const Er1Command> commands,
                                                double timeout_s) {
  const bool measured = timeout_s < 0;  // hurried stop commands are not round-trip samples
  if (timeout_s < 0) timeout_s = ReplyTimeoutLocked();
  // An adaptive deadline before the bound: when it passes, the motors are stopped at once
  // and the reply still has until the bound (a late reply is not yet a fault).
  const bool early_deadline = measured && timeout_s < options_.reply_timeout_s;
  // Several commands go out in one write and take effect together (the RCM answers them
  // in order, as it does the emergency stop's packets).
  // Once motion is inhibited (an emergency or safety stop), no command may start a wheel
  // again: a SETVEL other than 0 is refused, and so is an UPDATE that would latch one sent
  // before. A SetWheelSpeeds checks the inhibition once, then takes several round trips;
  // an emergency stop written in between (by a signal handler) was followed by its
  // remaining SETVEL and UPDATE, and one wheel drove on (er1_fatal_stop_test, once in CI).
  std::array<std::int32_t, 2> velocity = sent_velocity_;
  for (const Er1Command& command : commands) {
    const std::size_t axis = command.address == kEr1LeftAxis ? 0 : 1;
    if (command.opcode == Er1Opcode::kSetVel) velocity[axis] = command.argument;
    const bool starts = (command.opcode == Er1Opcode::kSetVel && command.argument != 0) ||
                        (command.opcode == Er1Opcode::kUpdate && velocity[axis] != 0);
    if (starts && inhibited_.load()) {
      throw Er1Error(Er1Fault::kProtocol, "ER-1 on '" + options_.serial.path +
                                              "': motion inhibited after a safety stop (" +
                                              command.ToString() + " not sent)");
    }
  }
  sent_velocity_ = velocity;
  std::vector<std::uint8_t> packet;
  std::size_t expected = 0;
  std::string where = "ER-1 on '" + options_.serial.path + "', ";
  for (const Er1Command& command : commands) {
    const std::vector<std::uint8_t> bytes = EncodeEr1Command(command);
    packet.insert(packet.end(), bytes.begin(), bytes.end());
    expected += static_cast<std::size_t>(Er1ReplyBytes(command.opcode));
    where += (&command == commands.data() ? "" : " + ") + command.ToString();
  }
  const auto decode = [&](const std::vector<std::uint8_t>& bytes) {
    std::vector<Er1Reply> replies;
    std::size_t at = 0;
    for (const Er1Command& command : commands) {
      const auto n = static_cast<std::size_t>(Er1ReplyBytes(command.opcode));
      const std::size_t from = std::min(at, bytes.size());
      replies.push_back(DecodeEr1Reply(
          command.opcode,
          std::span<const std::uint8_t>(bytes).subspan(from, std::min(n, bytes.size() - from))));
      at += n;
    }
    return replies;
  };
  try {
    port_->DiscardInput();
    const auto sent = std::chrono::steady_clock::now();
    port_->Write(packet);
    std::vector<std::uint8_t> reply = port_->Read(expected, timeout_s);
    if (reply.size() < expected && early_deadline) {
      // The RCM answers in order: these commands' replies, then one 2-byte reply per stop
      // packet. Only all of them, by the bound, make it a late reply.
      port_->Write(emergency_bytes_);
      stopped_ = true;
      const std::size_t before = reply.size();
      const double left_s =
          options_.reply_timeout_s -
          std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      const std::vector<std::uint8_t> rest =
          port_->Read(expected - before + kStopReplyBytes, std::max(left_s, 0.0));
      if (before + rest.size() == expected + kStopReplyBytes) {
        reply.insert(reply.end(), rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(expected - before));
        ++late_replies_;
        return decode(reply);
      }
      timeout_s = options_.reply_timeout_s;  // a fault: report it on what came before the stop
    }
    // A whole reply missing is a command the RCM never answered (lost or mangled on the
    // way): a timeout. Fewer bytes otherwise are a short reply (DecodeEr1Reply names them).
    const std::size_t missing = expected - std::min(expected, reply.size());
    const auto is_missing = [&](const Er1Command& c) {
      return static_cast<std::size_t>(Er1ReplyBytes(c.opcode)) == missing;
    };
    if (reply.empty() ||
        (commands.size() > 1 && std::any_of(commands.begin(), commands.end(), is_missing))) {
      std::ostringstream os;
      os << where << ": no reply within " << timeout_s * 1e3 << " ms";
      if (!reply.empty()) os << " to one of them (" << reply.size() << " of " << expected << " bytes)";
      if (early_deadline) os << " (motors stopped after " << ReplyTimeoutLocked() * 1e3 << " ms)";
      throw Er1Error(Er1Fault::kTimeout, os.str());
    }
    if (missing > 0 && commands.size() > 1) {
      std::ostringstream os;
      os << where << ": the replies have " << reply.size() << " bytes, expected " << expected;
      throw Er1Error(Er1Fault::kShortReply, os.str());
    }
    std::vector<Er1Reply> decoded = decode(reply);
    if (measured) {
      RecordRoundTripLocked(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count());
    }
    return decoded;
  } catch (const Er1Error& e) {
    if (std::string(e.what()).rfind("ER-1 on", 0) == 0) throw;
    throw Er1Error(e.fault(), where + ": " + e.what());
  }
}

int Er1Driver::late_replies() const {
  std::lock_guard lock(mutex_);
  return late_replies_;
}

std::int32_t Er1Driver::Initialize() {
  std::lock_guard lock(mutex_);
  const std::int32_t version =
      TransactLocked({kEr1LeftAxis, Er1Opcode::kGetVersion, 0}).Value();
  TransactLocked({kEr1RightAxis, Er1Opcode::kGetVersion, 0});
  for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) {
    TransactLocked({axis, Er1Opcode::kReset, 0});
    TransactLocked({axis, Er1Opcode::kSetMotorCmd, 0});
    TransactLocked({axis, Er1Opcode::kSetLimitSwitchMode, 0});
    TransactLocked({axis, Er1Opcode::kSetProfileMode, 1});
    TransactLocked({axis, Er1Opcode::kSetVel, 0});
    TransactLocked({axis, Er1Opcode::kSetAccel, 0});
    TransactLocked({axis, Er1Opcode::kSetDecel, 0});
  }
  TransactLocked({kEr1LeftAxis, Er1Opcode::kUpdate, 0});
  TransactLocked({kEr1RightAxis, Er1Opcode::kUpdate, 0});
  stopped_ = true;
  return version;
}

std::int32_t Er1Driver::VelocityUnits(double speed_mps, int axis_sign) const {
  return axis_sign * static_cast<std::int32_t>(speed_mps / options_.metres_per_tick);
}

void Er1Driver::SetWheelSpeeds(double left_mps, double right_mps) {
  if (!std::isfinite(left_mps) || !std::isfinite(right_mps)) {
    throw std::invalid_argument("ER-1: wheel speeds must be finite, got " +
                                std::to_string(left_mps) + ", " + std::to_string(right_mps));
  }
  // Player's per-wheel sanity check: scale both so the faster wheel is at the limit.
  const double limit = options_.max_wheel_speed_mps;
  const double fastest = std::max(std::abs(left_mps), std::abs(right_mps));
  if (fastest > limit) {
    left_mps *= limit / fastest;
    right_mps *= limit / fastest;
  }
  std::lock_guard lock(mutex_);
  if (inhibited_ && (left_mps != 0.0 || right_mps != 0.0)) {
    throw Er1Error(Er1Fault::kProtocol, "ER-1 on '" + options_.serial.path +
                                            "': motion inhibited after a safety stop");
  }
  const struct {
    std::uint8_t axis;
    double speed;
    int sign;
  } wheels[2] = {{kEr1LeftAxis, left_mps, options_.left_sign},
                 {kEr1RightAxis, right_mps, options_.right_sign}};
  // A late reply stops both axes and sets both pending velocities to zero. Mid-sequence,
  // the UPDATEs would then latch only the velocities sent after it: one wheel driving
  // alone, a pivot odometry cannot tell from an arc. So after a late reply the sequence
  // starts over without its UPDATEs; both wheels stay stopped until an UPDATE of both.
  for (int pass = 0; pass < 2; ++pass) {
    const int late_before = late_replies_;
    for (const auto& w : wheels) {
      TransactLocked({w.axis, Er1Opcode::kGetEventStatus, 0});
      if (stopped_) {
        TransactLocked({w.axis, Er1Opcode::kResetEventStatus, 0x0300});
        TransactLocked({w.axis, Er1Opcode::kSetMotorCmd, options_.motor_command});
        TransactLocked({w.axis, Er1Opcode::kSetProfileMode, 1});
      } else {
        TransactLocked({w.axis, Er1Opcode::kResetEventStatus, 0x0700});
      }
      TransactLocked({w.axis, Er1Opcode::kSetVel, VelocityUnits(w.speed, w.sign)});
      TransactLocked({w.axis, Er1Opcode::kSetAccel, options_.acceleration});
    }
    if (late_replies_ != late_before) continue;
    // Both UPDATEs in one write: the wheels change speed together, not a round trip apart
    // (the first wheel alone for that long is a pivot too).
    const Er1Command updates[2] = {{kEr1LeftAxis, Er1Opcode::kUpdate, 0},
                                   {kEr1RightAxis, Er1Opcode::kUpdate, 0}};
    TransactLocked(updates);
    if (late_replies_ != late_before) continue;  // stopped again after the UPDATEs
    stopped_ = false;
    return;
  }
}

void Er1Driver::Stop() {
  std::lock_guard lock(mutex_);
  for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) {
    TransactLocked({axis, Er1Opcode::kResetEventStatus, 0x0700});
    TransactLocked({axis, Er1Opcode::kSetVel, 0});
    TransactLocked({axis, Er1Opcode::kUpdate, 0});
    TransactLocked({axis, Er1Opcode::kReset, 0});
  }
  stopped_ = true;
}

std::string Er1Driver::StopNoThrow() noexcept {
  std::string errors;
  try {
    std::lock_guard lock(mutex_);
    bool hurry = false;
    auto attempt = [&](const Er1Command& c) {
      try {
        TransactLocked(c, hurry ? 0.002 : -1.0);
        return true;
      } catch (const Er1Error& e) {
        if (e.fault() == Er1Fault::kTimeout) hurry = true;
        if (!errors.empty()) errors += "; ";
        errors += e.what();
        return false;
      } catch (const std::exception& e) {
        if (!errors.empty()) errors += "; ";
        errors += e.what();
        return false;
      }
    };
    // Zero velocity and latch it on both axes before anything else.
    for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) {
      attempt({axis, Er1Opcode::kSetVel, 0});
      attempt({axis, Er1Opcode::kUpdate, 0});
    }
    for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) attempt({axis, Er1Opcode::kReset, 0});
    stopped_ = true;
  } catch (...) {
    if (errors.empty()) errors = "ER-1 stop failed";
  }
  return errors;
}

Er1Ticks Er1Driver::ReadTicks() {
  std::lock_guard lock(mutex_);
  const Er1Opcode op = options_.use_actual_position ? Er1Opcode::kGetActualPos : Er1Opcode::kGetCmdPos;
  // Both axes in one write: the RCM reads the positions back to back, so they are of one
  // instant. Read one exchange apart, a moving robot's second wheel would be read later
  // by a round trip plus however long this thread waits for the CPU in between: a heading
  // error of wheel speed x that delay / axle, which odometry integrates into sideways drift
  // (8-10 mm over 2.4 m at 0.4 m/s with 5 ms replies; over 5 mm in one ring-training drive
  // under load).
  const Er1Command reads[2] = {{kEr1LeftAxis, op, 0}, {kEr1RightAxis, op, 0}};
  if (options_.read_position_twice) TransactLocked(reads);  // Player discards the first replies
  const std::vector<Er1Reply> replies = TransactLocked(reads);
  Er1Ticks ticks;
  ticks.left = options_.left_sign * replies[0].Value();
  ticks.right = options_.right_sign * replies[1].Value();
  return ticks;
}

void Er1Driver::Reconnect() {
  std::lock_guard lock(mutex_);
  emergency_fd_.store(-1);  // never write the stop to whatever reuses the old number
  guardian_.reset();
  port_->Reopen();
  ArmEmergencyStop();
}

}  // namespace nbv::hw
