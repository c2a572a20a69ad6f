#include "nbv/hw/er1_emulator.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace nbv::hw {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

Er1Emulator::Er1Emulator(const Er1EmulatorOptions& options) : options_(options) {
  char dir_template[] = "/tmp/nbv_er1_XXXXXX";
  if (::mkdtemp(dir_template) == nullptr) {
    throw std::runtime_error(std::string("ER-1 emulator: mkdtemp failed: ") + std::strerror(errno));
  }
  dir_ = dir_template;
  link_path_ = dir_ + "/ttyER1";
  OpenPty();
  last_integration_ = Clock::now();
  const Eigen::Isometry3d& X = options_.initial_X_WB;
  pose_xy_yaw_ = Eigen::Vector3d(X.translation().x(), X.translation().y(),
                                 std::atan2(X.linear()(1, 0), X.linear()(0, 0)));
  thread_ = std::thread([this] { Run(); });
}

Er1Emulator::~Er1Emulator() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
  ClosePty();
  ::unlink(link_path_.c_str());
  ::unlink((link_path_ + ".new").c_str());
  ::rmdir(dir_.c_str());
}

void Er1Emulator::OpenPty() {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) {
    throw std::runtime_error(std::string("ER-1 emulator: posix_openpt failed: ") + std::strerror(errno));
  }
  char name[128];
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name, sizeof(name)) != 0) {
    ::close(master);
    throw std::runtime_error(std::string("ER-1 emulator: cannot set up the pty: ") + std::strerror(errno));
  }
  termios term{};
  if (::tcgetattr(master, &term) == 0) {
    ::cfmakeraw(&term);
    ::tcsetattr(master, TCSANOW, &term);
  }
  // Holding the slave open keeps the master readable while the driver reopens its end.
  slave_keepalive_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  const std::string tmp = link_path_ + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), link_path_.c_str()) != 0) {
    ::close(master);
    throw std::runtime_error("ER-1 emulator: cannot create the port link '" + link_path_ +
                             "': " + std::strerror(errno));
  }
  master_fd_ = master;
}

void Er1Emulator::ClosePty() noexcept {
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_keepalive_fd_ >= 0) ::close(slave_keepalive_fd_);
  master_fd_ = -1;
  slave_keepalive_fd_ = -1;
}

Er1Emulator::Axis Er1Emulator::axis(int index) const {
  std::lock_guard lock(mutex_);
  Integrate(Clock::now());
  return axes_[index & 1];
}

std::int32_t Er1Emulator::position(int index) const {
  return static_cast<std::int32_t>(std::llround(axis(index).position_ticks));
}

Eigen::Isometry3d Er1Emulator::true_X_WB() const {
  std::lock_guard lock(mutex_);
  Integrate(Clock::now());
  Eigen::Isometry3d X_WB = options_.initial_X_WB;
  X_WB.translation().x() = pose_xy_yaw_[0];
  X_WB.translation().y() = pose_xy_yaw_[1];
  X_WB.linear() = Eigen::AngleAxisd(pose_xy_yaw_[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X_WB;
}

bool Er1Emulator::motors_stopped() const {
  std::lock_guard lock(mutex_);
  return axes_[0].active_velocity == 0 && axes_[1].active_velocity == 0;
}

std::optional<Clock::time_point> Er1Emulator::stopped_at() const {
  std::lock_guard lock(mutex_);
  return stopped_at_;
}

std::vector<Er1Emulator::LoggedCommand> Er1Emulator::log() const {
  std::lock_guard lock(mutex_);
  return log_;
}

int Er1Emulator::rejected_packets() const {
  std::lock_guard lock(mutex_);
  return rejected_;
}

std::optional<Clock::time_point> Er1Emulator::fault_applied_at() const {
  std::lock_guard lock(mutex_);
  return fault_applied_at_;
}

void Er1Emulator::DropReplyBytes(int count) {
  std::lock_guard lock(mutex_);
  drop_bytes_ += count;
}

void Er1Emulator::DropCommandBytes(int count) {
  std::lock_guard lock(mutex_);
  drop_command_bytes_ += count;
}

void Er1Emulator::CorruptReplies(int count) {
  std::lock_guard lock(mutex_);
  corrupt_replies_ += count;
}

void Er1Emulator::Stall(double seconds) {
  std::lock_guard lock(mutex_);
  fault_applied_at_ = Clock::now();
  stall_until_ = *fault_applied_at_ + Seconds(seconds);
}

void Er1Emulator::Disconnect(double replug_after_s) {
  std::lock_guard lock(mutex_);
  disconnect_requested_ = true;
  replug_after_s_ = replug_after_s;
}

void Er1Emulator::Integrate(Clock::time_point now) const {
  const double dt = std::chrono::duration<double>(now - last_integration_).count();
  last_integration_ = now;
  for (Axis& a : axes_) {
    const double delta = a.active_velocity * options_.ticks_per_s_per_velocity_unit * dt;
    a.position_ticks += delta;
    a.odometer_ticks += delta;
  }
  // Exact differential-drive motion at constant wheel speeds over dt.
  const double k = options_.ticks_per_s_per_velocity_unit * options_.metres_per_tick;
  const double vl = options_.left_sign * axes_[0].active_velocity * k;
  const double vr = options_.right_sign * axes_[1].active_velocity * k;
  const double v = (vl + vr) / 2.0, w = (vr - vl) / options_.axle_length_m;
  double& x = pose_xy_yaw_[0];
  double& y = pose_xy_yaw_[1];
  double& yaw = pose_xy_yaw_[2];
  if (std::abs(w * dt) < 1e-9) {
    x += v * dt * std::cos(yaw);
    y += v * dt * std::sin(yaw);
  } else {
    x += v / w * (std::sin(yaw + w * dt) - std::sin(yaw));
    y -= v / w * (std::cos(yaw + w * dt) - std::cos(yaw));
  }
  yaw += w * dt;
}

std::vector<std::uint8_t> Er1Emulator::Handle(const Er1Command& command) {
  const Clock::time_point now = Clock::now();
  Integrate(now);
  log_.push_back({now, command});
  Axis& a = axes_[command.address & 1];
  const bool was_moving = axes_[0].active_velocity != 0 || axes_[1].active_velocity != 0;
  std::int32_t value = 0;
  switch (command.opcode) {
    case Er1Opcode::kSetVel: a.pending_velocity = command.argument; break;
    case Er1Opcode::kUpdate: a.active_velocity = a.pending_velocity; break;
    case Er1Opcode::kReset:
    {
      Axis fresh;
      fresh.position_ticks = options_.reset_clears_position ? 0.0 : a.position_ticks;
      fresh.resets = a.resets + 1;
      fresh.odometer_ticks = a.odometer_ticks;
      a = fresh;
    }
      break;
    case Er1Opcode::kSetMotorCmd: a.motor_command = command.argument; break;
    case Er1Opcode::kSetProfileMode: a.profile_mode = command.argument; break;
    case Er1Opcode::kSetAccel: a.acceleration = command.argument; break;
    case Er1Opcode::kGetCmdPos:
    case Er1Opcode::kGetActualPos:
      value = static_cast<std::int32_t>(std::llround(a.position_ticks));
      break;
    case Er1Opcode::kGetVersion: value = options_.version_word; break;
    default: break;
  }
  const bool moving = axes_[0].active_velocity != 0 || axes_[1].active_velocity != 0;
  if (was_moving && !moving) stopped_at_ = now;
  const int data_bytes = Er1ReplyBytes(command.opcode) - 2;
  if (data_bytes == 0) return EncodeEr1Reply(0x00, {});
  return EncodeEr1ValueReply(0x00, value, data_bytes);
}

void Er1Emulator::SendReply(std::vector<std::uint8_t> reply) {
  if (corrupt_replies_ > 0) {
    reply[1] ^= 0x5A;
    --corrupt_replies_;
    fault_applied_at_ = Clock::now();
  }
  if (drop_bytes_ > 0) {
    const int n = std::min<int>(drop_bytes_, static_cast<int>(reply.size()));
    reply.resize(reply.size() - static_cast<std::size_t>(n));
    drop_bytes_ -= n;
    fault_applied_at_ = Clock::now();
  }
  // A latency, not a throughput limit: the next commands are parsed meanwhile, as a slow
  // link delays the bytes in transit and not the controller.
  outgoing_.push_back({Clock::now() + Seconds(options_.reply_delay_s), std::move(reply)});
  WriteDueReplies(Clock::now());
}

void Er1Emulator::WriteDueReplies(Clock::time_point now) {
  while (!outgoing_.empty() && outgoing_.front().first <= now) {
    const std::vector<std::uint8_t>& reply = outgoing_.front().second;
    std::size_t written = 0;
    while (written < reply.size()) {
      const ssize_t n = ::write(master_fd_, reply.data() + written, reply.size() - written);
      if (n <= 0) {
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        break;
      }
      written += static_cast<std::size_t>(n);
    }
    outgoing_.pop_front();
  }
}

void Er1Emulator::Run() {
  std::vector<std::uint8_t> buffer;
  Clock::time_point last_byte = Clock::now();
  bool replug_pending = false;
  Clock::time_point replug_at{};
  while (!quit_) {
    Clock::time_point now = Clock::now();
    bool stalled = false;
    {
      std::lock_guard lock(mutex_);
      if (disconnect_requested_) {
        disconnect_requested_ = false;
        fault_applied_at_ = now;
        ClosePty();
        ::unlink(link_path_.c_str());
        buffer.clear();
        outgoing_.clear();
        if (replug_after_s_ >= 0) {
          replug_pending = true;
          replug_at = now + Seconds(replug_after_s_);
        }
      }
      stalled = now < stall_until_;
    }
    if (master_fd_ < 0) {
      if (replug_pending && now >= replug_at) {
        replug_pending = false;
        std::lock_guard lock(mutex_);
        OpenPty();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (stalled) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      WriteDueReplies(Clock::now());
    }
    pollfd p{master_fd_, POLLIN, 0};
    if (::poll(&p, 1, outgoing_.empty() ? 2 : 1) > 0 && (p.revents & POLLIN)) {
      std::uint8_t chunk[256];
      const ssize_t n = ::read(master_fd_, chunk, sizeof(chunk));
      if (n > 0) {
        buffer.insert(buffer.end(), chunk, chunk + n);
        last_byte = Clock::now();
      }
    }
    now = Clock::now();
    std::lock_guard lock(mutex_);
    while (drop_command_bytes_ > 0 && !buffer.empty()) {
      buffer.erase(buffer.begin());
      --drop_command_bytes_;
      fault_applied_at_ = now;
    }
    // Parse every complete packet; resynchronise byte by byte on garbage.
    while (buffer.size() >= 4) {
      if (buffer[2] != 0x00 || !IsKnownEr1Opcode(buffer[3])) {
        ++rejected_;
        buffer.erase(buffer.begin());
        continue;
      }
      const auto length =
          static_cast<std::size_t>(4 + Er1ArgumentBytes(static_cast<Er1Opcode>(buffer[3])));
      if (buffer.size() < length) break;
      const std::span<const std::uint8_t> packet(buffer.data(), length);
      if (!Er1ChecksumOk(packet)) {
        ++rejected_;
        buffer.erase(buffer.begin());
        continue;
      }
      const Er1Command command = DecodeEr1Command(packet);
      buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(length));
      SendReply(Handle(command));
    }
    if (!buffer.empty() && now - last_byte > Seconds(options_.inter_byte_timeout_s)) {
      ++rejected_;
      buffer.clear();
    }
  }
}

}  // namespace nbv::hw
