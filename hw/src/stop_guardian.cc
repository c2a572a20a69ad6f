#include "nbv/hw/stop_guardian.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace nbv::hw {
namespace {

// The child: async-signal-safe calls only (the parent may have threads holding locks).
[[noreturn]] void GuardianMain(int arm_fd, int serial_fd, const std::uint8_t* bytes,
                               std::size_t count) {
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(s, SIG_IGN);
  for (int s : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(s, SIG_DFL);
  const unsigned lo = static_cast<unsigned>(std::min(arm_fd, serial_fd));
  const unsigned hi = static_cast<unsigned>(std::max(arm_fd, serial_fd));
  if (lo > 3) ::close_range(3, lo - 1, 0);
  if (hi > lo + 1) ::close_range(lo + 1, hi - 1, 0);
  ::close_range(hi + 1, ~0U, 0);
  char c = 0;
  ssize_t n = 0;
  do {
    n = ::read(arm_fd, &c, 1);
  } while (n < 0 && errno == EINTR);
  if (n == 0) {  // the parent is gone without disarming: stop the robot
    std::size_t written = 0;
    for (int attempt = 0; written < count && attempt < 1000; ++attempt) {
      const ssize_t w = ::write(serial_fd, bytes + written, count - written);
      if (w > 0) written += static_cast<std::size_t>(w);
      else if (w < 0 && errno != EAGAIN && errno != EINTR) break;
    }
  }
  ::_exit(0);
}

}  // namespace

StopGuardian::StopGuardian(int serial_fd, std::span<const std::uint8_t> stop_bytes) {
  std::array<std::uint8_t, 64> bytes{};
  if (stop_bytes.size() > bytes.size()) {
    throw std::invalid_argument("stop guardian: more than 64 stop bytes");
  }
  std::copy(stop_bytes.begin(), stop_bytes.end(), bytes.begin());
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("stop guardian: pipe failed: ") + std::strerror(errno));
  }
  pid_ = ::fork();
  if (pid_ < 0) {
    const std::string why = std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("stop guardian: fork failed: " + why);
  }
  if (pid_ == 0) GuardianMain(fds[0], serial_fd, bytes.data(), stop_bytes.size());
  ::close(fds[0]);
  arm_fd_ = fds[1];
}

StopGuardian::~StopGuardian() {
  [[maybe_unused]] const ssize_t n = ::write(arm_fd_, "q", 1);  // disarm: exit, no stop
  ::close(arm_fd_);
  while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace nbv::hw
