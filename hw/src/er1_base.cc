#include "nbv/hw/er1_base.h"

#include "nbv/core/action_space.h"

#include <csignal>
#include <cmath>
#include <sstream>

namespace nbv::hw {
namespace {

// How long the destructor keeps reopening a hung-up port to deliver the final stop.
constexpr std::chrono::seconds kShutdownStopRetry{2};

using SteadyClock = std::chrono::steady_clock;

// Signals are process-wide: one Er1Base at a time owns the SIGINT and SIGTERM handlers.
std::atomic<int> g_stop_signal{0};  // the signal received, 0 for none
std::atomic<bool> g_signals_owned{false};
struct sigaction g_previous_sigint {};
struct sigaction g_previous_sigterm {};

extern "C" void OnStopSignal(int signal) { g_stop_signal.store(signal); }

const struct sigaction& PreviousAction(int signal) {
  return signal == SIGTERM ? g_previous_sigterm : g_previous_sigint;
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             SteadyClock::now().time_since_epoch())
      .count();
}

[[noreturn]] void BadBaseOption(const std::string& field, double value,
                                const std::string& allowed) {
  std::ostringstream os;
  os << "hw.base." << field << " = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

void Er1BaseOptions::Validate() const {
  er1.Validate();
  follower.Validate();
  if (std::abs(follower.axle_length_m - er1.axle_length_m) > 1e-9) {
    std::ostringstream os;
    os << "hw.base.follower.axle_length_m = " << follower.axle_length_m
       << " differs from hw.er1.axle_length_m = " << er1.axle_length_m
       << ": the ring follower and the driver must use the same axle";
    throw std::invalid_argument(os.str());
  }
  if (!std::isfinite(initial_ring_angle_rad)) {
    BadBaseOption("initial_ring_angle_rad", initial_ring_angle_rad, "must be finite");
  }
  if (!(control_period_s >= 0.005 && control_period_s <= 1.0)) {
    BadBaseOption("control_period_s", control_period_s, "must be in [0.005, 1] s");
  }
  if (!(stop_deadline_s > 0.0 && stop_deadline_s <= 1.0)) {
    BadBaseOption("stop_deadline_s", stop_deadline_s, "must be in (0, 1] s");
  }
}

Er1Base::Er1Base(const Er1BaseOptions& options, const Clock* clock)
    : options_((options.Validate(), options)),
      own_clock_(clock == nullptr ? MakeWallClock() : nullptr),
      clock_(clock == nullptr ? own_clock_.get() : clock),
      driver_(options_.er1),
      follower_(options_.follower) {
  driver_.Initialize();
  odometry_.X_WB = RingBasePose(options_.initial_ring_angle_rad, options_.follower.ring_radius_m);
  odometry_.ring_angle_rad = options_.initial_ring_angle_rad;
  odometry_.stamp_s = clock_->Now();
  last_ticks_ = driver_.ReadTicks();
  // The driver installed the fatal stop handlers first: where SIGINT/SIGTERM had the
  // default action, that handler is the "previous" one re-raised after our stop.
  if (options_.handle_stop_signals && !g_signals_owned.exchange(true)) {
    g_stop_signal.store(0);
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, &g_previous_sigint);
    sigaction(SIGTERM, &action, &g_previous_sigterm);
    signals_installed_ = true;
  }
  heartbeat_ns_ = NowNs();
  control_ = std::thread([this] { ControlLoop(); });
  watchdog_ = std::thread([this] { WatchdogLoop(); });
}

Er1Base::~Er1Base() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    follower_.Cancel();
    busy_ = false;
  }
  wake_.notify_all();
  // Stop at once (an exception may be unwinding past us); the inhibit keeps a control step
  // in flight from restarting the motors before its thread is joined.
  driver_.InhibitMotion();
  driver_.StopNoThrow();
  if (control_.joinable()) control_.join();
  if (watchdog_.joinable()) watchdog_.join();
  // Shutting down always leaves the motors stopped (Player's Shutdown does the same). After
  // a hang-up the control loop that kept reopening the port is gone: keep trying here for
  // kShutdownStopRetry, so that an adapter re-plugged meanwhile still gets the stop (a run
  // ends within a frame of the fault, often before the port is back).
  std::string errors = driver_.StopNoThrow();
  const auto give_up = SteadyClock::now() + kShutdownStopRetry;
  while (!errors.empty() && SteadyClock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    try {
      driver_.Reconnect();
      errors = driver_.StopNoThrow();
    } catch (...) {
    }
  }
  if (signals_installed_) {
    sigaction(SIGINT, &g_previous_sigint, nullptr);
    sigaction(SIGTERM, &g_previous_sigterm, nullptr);
    g_signals_owned.store(false);
  }
}

std::optional<Er1FaultRecord> Er1Base::fault() const {
  std::lock_guard lock(mutex_);
  return fault_;
}

std::optional<std::string> Er1Base::DoFaultMessage() const {
  std::lock_guard lock(mutex_);
  if (!fault_) return std::nullopt;
  return fault_->message;
}

void Er1Base::ReportFault(const std::string& message) noexcept {
  std::lock_guard lock(mutex_);
  Fault(message);
}

// Called with mutex_ held. Stops first, records afterwards.
void Er1Base::Fault(const std::string& message) noexcept {
  if (fault_) return;
  fault_flag_ = true;
  try {
    fault_ = Er1FaultRecord{message, SteadyClock::now(), std::nullopt};
  } catch (...) {
    fault_ = Er1FaultRecord{};
  }
  follower_.Cancel();
  busy_ = false;
  driver_.InhibitMotion();
  const std::string errors = driver_.StopNoThrow();
  stop_confirmed_ = errors.empty();
  if (stop_confirmed_) fault_->stop_sent = SteadyClock::now();
}

void Er1Base::RetryStop() noexcept {
  std::string errors = driver_.StopNoThrow();
  if (!errors.empty()) {
    try {
      driver_.Reconnect();  // a re-plugged adapter reappears at the same path
      errors = driver_.StopNoThrow();
    } catch (...) {
    }
  }
  if (errors.empty()) {
    std::lock_guard lock(mutex_);
    stop_confirmed_ = true;
    if (fault_ && !fault_->stop_sent) fault_->stop_sent = SteadyClock::now();
  }
}

void Er1Base::ControlLoop() {
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options_.control_period_s));
  auto next = SteadyClock::now();
  std::unique_lock lock(mutex_);
  while (!quit_) {
    next += period;
    const auto now = SteadyClock::now();
    if (next < now) next = now + period;
    wake_.wait_until(lock, next, [this] { return quit_; });
    if (quit_) break;
    heartbeat_ns_ = NowNs();
    if (fault_) {
      if (!stop_confirmed_) {
        lock.unlock();
        RetryStop();
        lock.lock();
      }
      continue;
    }
    try {
      StepLocked();
    } catch (const std::exception& e) {
      Fault(e.what());
    } catch (...) {
      Fault("ER-1 control loop: unknown exception");
    }
  }
}

void Er1Base::WatchdogLoop() {
  const std::int64_t stall_ns = static_cast<std::int64_t>(
      (options_.control_period_s + 0.5) * 1e9);  // generous: CI machines are loaded
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (quit_) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (const int signal = signals_installed_ ? g_stop_signal.exchange(0) : 0; signal != 0) {
      EmergencyStop(signal == SIGTERM ? "interrupted by SIGTERM" : "interrupted by SIGINT");
      if (options_.reraise_stop_signal) {
        sigaction(signal, &PreviousAction(signal), nullptr);
        std::raise(signal);
      }
      continue;
    }
    if (!fault_flag_ && NowNs() - heartbeat_ns_.load() > stall_ns) {
      EmergencyStop("control loop stalled");
    }
  }
}

// The watchdog's stop: sent without waiting for the state lock (the control loop may be
// mid-step or stuck in it; the inhibit keeps its next velocity command from overtaking
// this stop), recorded afterwards.
void Er1Base::EmergencyStop(const std::string& cause) noexcept {
  const auto detected = SteadyClock::now();
  fault_flag_ = true;
  driver_.InhibitMotion();
  const std::string errors = driver_.StopNoThrow();
  std::lock_guard lock(mutex_);
  if (!fault_) {
    try {
      fault_ = Er1FaultRecord{
          "ER-1 on '" + options_.er1.serial.path + "': " + cause + ", motors stopped", detected,
          std::nullopt};
    } catch (...) {
      fault_ = Er1FaultRecord{};
    }
    if (errors.empty()) fault_->stop_sent = SteadyClock::now();
    stop_confirmed_ = errors.empty();
  }
  follower_.Cancel();
  busy_ = false;
}

void Er1Base::IntegrateLocked(const Er1Ticks& ticks) {
  // Player's UpdateOdom: mid-point integration of the wheel travel since the last poll.
  const double m = options_.er1.metres_per_tick;
  const double dl = static_cast<double>(ticks.left - last_ticks_.left) * m;
  const double dr = static_cast<double>(ticks.right - last_ticks_.right) * m;
  last_ticks_ = ticks;
  const double da = (dr - dl) / options_.er1.axle_length_m;
  const double dd = (dl + dr) / 2.0;
  Eigen::Isometry3d& X_WB = odometry_.X_WB;
  const double yaw = std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0));
  X_WB.translation() += Eigen::Vector3d(dd * std::cos(yaw + da / 2), dd * std::sin(yaw + da / 2), 0);
  X_WB.linear() = Eigen::AngleAxisd(yaw + da, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  odometry_.left_wheel_m += dl;
  odometry_.right_wheel_m += dr;
  odometry_.ring_angle_rad = RingFollower::RingAngle(X_WB, odometry_.ring_angle_rad);
  odometry_.stamp_s = clock_->Now();
}

void Er1Base::StepLocked() {
  IntegrateLocked(driver_.ReadTicks());
  if (!busy_) return;
  const WheelCommand command = follower_.Step(odometry_.X_WB);
  if (command.done || !follower_.active()) {
    HaltLocked();
    busy_ = false;
    return;
  }
  driver_.SetWheelSpeeds(command.left_mps, command.right_mps);
}

void Er1Base::HaltLocked() {
  // Zero velocity first, integrate the last travel, then Player's stop (which RESETs the
  // controller and so zeroes its positions: re-read the baseline afterwards).
  driver_.SetWheelSpeeds(0.0, 0.0);
  IntegrateLocked(driver_.ReadTicks());
  driver_.Stop();
  last_ticks_ = driver_.ReadTicks();
}

void Er1Base::DoExecute(const RingAction& action) {
  std::lock_guard lock(mutex_);
  if (fault_) {
    throw std::runtime_error("ER-1 on '" + options_.er1.serial.path +
                             "' refuses " + action.ToString() + " after a fault: " +
                             fault_->message);
  }
  follower_.Start(action);
  busy_ = true;
}

bool Er1Base::DoIsIdle() const {
  std::lock_guard lock(mutex_);
  return !busy_;
}

Odometry Er1Base::DoGetOdometry() const {
  std::lock_guard lock(mutex_);
  return odometry_;
}

void Er1Base::DoStop() noexcept {
  std::lock_guard lock(mutex_);
  follower_.Cancel();
  busy_ = false;
  if (fault_) return;  // already stopped by the fault path
  try {
    HaltLocked();
  } catch (const std::exception& e) {
    Fault(e.what());
  } catch (...) {
    Fault("ER-1 stop: unknown exception");
  }
}

}  // namespace nbv::hw
