#include "nbv/hw/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/hw/er1_protocol.h"

namespace nbv::hw {
namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return 0;
  }
}

std::string Errno() { return std::strerror(errno); }

}  // namespace

void SerialPortOptions::Validate() const {
  if (path.empty()) throw std::invalid_argument("serial port: path is empty");
  ThrowUnlessInBounds(*this, "serial port '" + path + "': ");
  if (BaudConstant(baud) == 0) {
    throw std::invalid_argument("serial port '" + path + "': baud = " + std::to_string(baud) +
                                " is not one of 9600, 19200, 38400, 57600, 115200, 230400");
  }
}

SerialPort::SerialPort(const SerialPortOptions& options) : options_(options) {
  options_.Validate();
  Open();
}

SerialPort::~SerialPort() { Close(); }

void SerialPort::Open() {
  fd_ = ::open(options_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::runtime_error("serial port '" + options_.path + "': cannot open: " + Errno());
  }
  termios term{};
  if (::tcgetattr(fd_, &term) < 0) {
    const std::string why = Errno();
    Close();
    throw std::runtime_error("serial port '" + options_.path + "': not a terminal: " + why);
  }
  ::cfmakeraw(&term);
  term.c_cc[VMIN] = 0;
  term.c_cc[VTIME] = static_cast<cc_t>(options_.vtime_deciseconds);
  ::cfsetispeed(&term, BaudConstant(options_.baud));
  ::cfsetospeed(&term, BaudConstant(options_.baud));
  if (::tcsetattr(fd_, TCSANOW, &term) < 0) {
    const std::string why = Errno();
    Close();
    throw std::runtime_error("serial port '" + options_.path + "': cannot set raw mode at " +
                             std::to_string(options_.baud) + " baud: " + why);
  }
}

void SerialPort::Close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialPort::Reopen() {
  Close();
  Open();
}

void SerialPort::Write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw Er1Error(Er1Fault::kDisconnected, "serial port '" + options_.path + "' is closed");
  std::size_t written = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n > 0) {
      written += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (std::chrono::steady_clock::now() > deadline) {
        throw Er1Error(Er1Fault::kTimeout, "serial port '" + options_.path + "': write blocked");
      }
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 5);
      continue;
    }
    const bool hung_up = errno == EIO || errno == EPIPE || errno == ENXIO || errno == ENODEV;
    throw Er1Error(hung_up ? Er1Fault::kDisconnected : Er1Fault::kIo,
                   "serial port '" + options_.path + "': write failed: " + Errno());
  }
  if (options_.toggle_dtr) {
    // Player toggles DTR after every write and ignores the result; a pty says ENOTTY.
    int lines = 0;
    if (::ioctl(fd_, TIOCMGET, &lines) == 0) {
      lines = dtr_high_ ? (lines & ~TIOCM_DTR) : (lines | TIOCM_DTR);
      if (::ioctl(fd_, TIOCMSET, &lines) != 0) ++dtr_failures_;
    } else {
      ++dtr_failures_;
    }
    dtr_high_ = !dtr_high_;
  }
}

std::vector<std::uint8_t> SerialPort::Read(std::size_t count, double timeout_s) {
  if (fd_ < 0) throw Er1Error(Er1Fault::kDisconnected, "serial port '" + options_.path + "' is closed");
  std::vector<std::uint8_t> out;
  out.reserve(count);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  std::uint8_t buf[64];
  while (out.size() < count) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd_, POLLIN, 0};
    const int wait_ms = static_cast<int>((left.count() + 999) / 1000);
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw Er1Error(Er1Fault::kIo, "serial port '" + options_.path + "': poll failed: " + Errno());
    }
    if (r == 0) continue;
    if (p.revents & POLLIN) {
      const std::size_t want = std::min(sizeof(buf), count - out.size());
      const ssize_t n = ::read(fd_, buf, want);
      if (n > 0) {
        out.insert(out.end(), buf, buf + n);
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      throw Er1Error(Er1Fault::kDisconnected,
                     "serial port '" + options_.path + "': line hung up (read: " +
                         (n == 0 ? std::string("end of file") : Errno()) + ")");
    }
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
      throw Er1Error(Er1Fault::kDisconnected, "serial port '" + options_.path + "': line hung up");
    }
  }
  return out;
}

void SerialPort::DiscardInput() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

}  // namespace nbv::hw
