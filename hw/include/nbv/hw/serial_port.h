#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nbv/core/name_value.h"

namespace nbv::hw {

/// Settings of a raw serial line (Player's ER-1 settings by default).
struct SerialPortOptions {
  std::string path = "/dev/ttyUSB0";  ///< device (or a symlink to one)
  int baud = 230400;                  ///< one of 9600, 19200, 38400, 57600, 115200, 230400
  int vtime_deciseconds = 20;         ///< VTIME: the tty's own inter-byte read timeout
  bool toggle_dtr = true;  ///< after each write, toggle DTR with TIOCMSET (result ignored)

  /// The fields and their ranges (name_value.h); the baud rate is one of the list above.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(path));
    a->Visit(NBV_NVP(baud), Bounds{9600, 230400});
    a->Visit(NBV_NVP(vtime_deciseconds), Bounds{0, 255});
    a->Visit(NBV_NVP(toggle_dtr));
  }

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// A serial port in raw mode (cfmakeraw, VMIN=0, VTIME from the options). Reads wait with
/// poll() up to a deadline so reply timeouts can be much shorter than VTIME. Not
/// thread-safe: one owner (the ER-1 driver serialises access).
class SerialPort {
 public:
  /// Opens and configures the port. Throws std::runtime_error naming the path and errno
  /// text when it cannot be opened or is not a terminal.
  explicit SerialPort(const SerialPortOptions& options);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Writes all bytes, then toggles DTR (if enabled; failures such as ENOTTY on a
  /// pseudo-terminal are ignored as Player does). Throws Er1Error(kDisconnected) when the
  /// line has hung up, Er1Error(kIo) on other errors.
  void Write(std::span<const std::uint8_t> bytes);
  /// Reads until `count` bytes arrived or `timeout_s` passed; returns what arrived (fewer
  /// bytes on timeout). Throws Er1Error(kDisconnected) when the line hung up.
  std::vector<std::uint8_t> Read(std::size_t count, double timeout_s);
  /// Discards unread input (stale replies).
  void DiscardInput();
  /// Closes and opens the path again (a USB serial adapter that was re-plugged).
  void Reopen();
  /// Number of DTR toggles whose ioctl failed (ENOTTY on a pty), for diagnostics.
  int dtr_failures() const { return dtr_failures_; }
  const std::string& path() const { return options_.path; }
  /// The open descriptor (-1 while closed), for the emergency stop's write(2).
  int fd() const { return fd_; }

 private:
  void Open();
  void Close() noexcept;

  SerialPortOptions options_;
  int fd_ = -1;
  bool dtr_high_ = true;
  int dtr_failures_ = 0;
};

}  // namespace nbv::hw
