#pragma once

#include <sys/types.h>

#include <array>
#include <cstdint>
#include <span>

namespace nbv::hw {

/// A tiny child process that stops the robot when its parent dies in a way no handler
/// can catch (SIGKILL, the OOM killer): it holds a duplicate of the serial descriptor and
/// the read end of a pipe whose write end only the parent holds; when the parent dies the
/// kernel closes that end, the child's read returns end-of-file, and the child writes the
/// stop bytes to the port, then exits. Needed because the ER-1's RCM has no command
/// timeout of its own (shared/reference/hardware.md lists none): without it a killed
/// process leaves the motors at their last velocity. Destruction disarms the child (it
/// exits without writing) and reaps it.
///
/// The child is forked (no exec) and calls only async-signal-safe functions: close_range,
/// signal, read, write, _exit. It closes every other descriptor it inherited and ignores
/// SIGINT, SIGTERM, SIGHUP and SIGQUIT, so a Ctrl-C to the process group leaves it armed.
class StopGuardian {
 public:
  /// Forks the guardian for `serial_fd`; `stop_bytes` (at most 64) are copied. Throws
  /// std::runtime_error naming the errno text when pipe or fork fails.
  StopGuardian(int serial_fd, std::span<const std::uint8_t> stop_bytes);
  ~StopGuardian();
  StopGuardian(const StopGuardian&) = delete;
  StopGuardian& operator=(const StopGuardian&) = delete;

  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int arm_fd_ = -1;  // the pipe's write end: closed by the kernel when this process dies
};

}  // namespace nbv::hw
