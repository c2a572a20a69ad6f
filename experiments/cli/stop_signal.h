#pragma once

#include <atomic>
#include <csignal>

namespace nbv::cli {

/// While alive, SIGINT and SIGTERM set a flag instead of killing the process, so that a
/// run stops its robot and leaves a flushed, valid run directory. A second signal kills.
class StopSignal {
 public:
  StopSignal() {
    Flag().store(false);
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

 private:
  static std::atomic<bool>& Flag() {
    static std::atomic<bool> flag{false};
    return flag;
  }
  static void Handle(int signal) {
    if (Flag().exchange(true)) {
      std::signal(signal, SIG_DFL);
      std::raise(signal);
    }
  }
  using Handler = void (*)(int);
  Handler previous_int_;
  Handler previous_term_;
};

}  // namespace nbv::cli
