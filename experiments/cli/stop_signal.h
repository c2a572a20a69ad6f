#pragma once

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include "nbv/core/emergency_stop.h"

namespace nbv::cli {

/// While alive, SIGINT and SIGTERM set a flag instead of killing the process, so that a
/// run stops its robot and leaves a flushed, valid run directory; signal() says which
/// (the exit status is then 128 + signal: 130 for SIGINT, 143 for SIGTERM, as a shell
/// reports a process killed by it). A second signal runs the emergency stops (a robot base
/// in use is commanded to stop: nbv/core/emergency_stop.h), says on stderr that the final
/// report is skipped, then kills.
class StopSignal {
 public:
  StopSignal() {
    Flag().store(false);
    Signal().store(0);
    previous_int_ = std::signal(SIGINT, &Handle);
    previous_term_ = std::signal(SIGTERM, &Handle);
  }
  ~StopSignal() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;
  const std::atomic<bool>& flag() const { return Flag(); }
  /// The first signal received (SIGINT or SIGTERM), 0 before any.
  int signal() const { return Signal().load(); }
  /// The exit status for a run the signal stopped: 128 + signal().
  int exit_status() const { return 128 + signal(); }

 private:
  static std::atomic<bool>& Flag() {
    static std::atomic<bool> flag{false};
    return flag;
  }
  static std::atomic<int>& Signal() {
    static std::atomic<int> signal{0};
    return signal;
  }
  static void Handle(int signal) {
    int none = 0;
    Signal().compare_exchange_strong(none, signal);
    if (Flag().exchange(true)) {
      // Only async-signal-safe calls here: the emergency stops, write(2), signal, raise.
      RunEmergencyStopsBeforeDeath();
      const char* message =
          "\nnbv: second signal: stopping now, without the final report (the run "
          "directory has every frame written so far)\n";
      [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, std::strlen(message));
      std::signal(signal, SIG_DFL);
      std::raise(signal);
    }
  }
  using Handler = void (*)(int);
  Handler previous_int_;
  Handler previous_term_;
};

}  // namespace nbv::cli
