#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace nbv::hw {

/// Opcodes of the ER-1 Robot Control Module (a PMD Navigator motion chip), as Player's
/// er1 driver names them (shared/reference/hardware.md).
enum class Er1Opcode : std::uint8_t {
  kNoop = 0x00,
  kSetVel = 0x11,
  kUpdate = 0x1A,
  kGetCmdPos = 0x1D,
  kGetEventStatus = 0x31,
  kResetEventStatus = 0x34,
  kReset = 0x39,
  kGetActualPos = 0x37,
  kSetMotorCmd = 0x77,
  kSetLimitSwitchMode = 0x80,
  kGetVersion = 0x8F,
  kSetAccel = 0x90,
  kSetDecel = 0x91,
  kSetProfileMode = 0xA0,
  kSetStopMode = 0xD0,
  kReadAnalog = 0xEF,
};

/// Motor axis address bytes: 0x00 is the left wheel, 0x01 the right.
inline constexpr std::uint8_t kEr1LeftAxis = 0x00;
inline constexpr std::uint8_t kEr1RightAxis = 0x01;

/// What went wrong talking to the controller.
enum class Er1Fault { kTimeout, kShortReply, kChecksum, kDisconnected, kIo, kProtocol };
/// "timeout", "short reply", "checksum", "disconnected", "i/o", "protocol".
std::string ToString(Er1Fault fault);

/// A failed exchange with the ER-1 (std::runtime_error whose text names the port, the
/// command and what was received).
class Er1Error : public std::runtime_error {
 public:
  Er1Error(Er1Fault fault, const std::string& message)
      : std::runtime_error(message), fault_(fault) {}
  Er1Fault fault() const { return fault_; }

 private:
  Er1Fault fault_;
};

/// True when `opcode` is one this codec knows.
bool IsKnownEr1Opcode(std::uint8_t opcode);
/// Number of argument bytes a command with `opcode` carries: 0, 2 or 4. Throws
/// std::invalid_argument for an unknown opcode.
int Er1ArgumentBytes(Er1Opcode opcode);
/// Number of bytes the controller replies to `opcode` with: 2 for setters, 4 for
/// GETEVENTSTATUS, 6 for GETVERSION, GETCMDPOS, GETACTUALPOS and READANALOG.
int Er1ReplyBytes(Er1Opcode opcode);
/// "SETVEL", "GETVERSION", ...
std::string Er1OpcodeName(Er1Opcode opcode);

/// The byte that makes all bytes of `packet` sum to 0 mod 256 when stored at index 1
/// (0x100 minus the sum of every byte except index 1).
std::uint8_t Er1Checksum(std::span<const std::uint8_t> packet);
/// True when the bytes sum to 0 mod 256 (every valid command and reply does).
bool Er1ChecksumOk(std::span<const std::uint8_t> packet);

/// One command packet: [address][checksum][0x00][opcode][argument, MSB first].
struct Er1Command {
  std::uint8_t address = kEr1LeftAxis;
  Er1Opcode opcode = Er1Opcode::kNoop;
  std::int32_t argument = 0;  ///< sign-extended for 2-byte arguments on decode

  std::string ToString() const;
  bool operator==(const Er1Command&) const = default;
};

/// Encodes a command; a 2-byte argument must fit in 16 bits (signed or unsigned), else
/// std::invalid_argument naming the opcode and value.
std::vector<std::uint8_t> EncodeEr1Command(const Er1Command& command);
/// Decodes a complete command packet (length must be 4 + Er1ArgumentBytes). Throws
/// Er1Error(kChecksum) when the bytes do not sum to zero, Er1Error(kProtocol) for a bad
/// length, a non-zero third byte or an unknown opcode.
Er1Command DecodeEr1Command(std::span<const std::uint8_t> packet);

/// A reply: [status][checksum][data...], all bytes summing to 0 mod 256.
struct Er1Reply {
  std::uint8_t status = 0;
  std::vector<std::uint8_t> data;  ///< 0, 2 or 4 bytes, MSB first

  /// The data as a big-endian signed integer (2 or 4 bytes).
  std::int32_t Value() const;
};

/// Encodes a reply with a valid checksum (used by the emulator).
std::vector<std::uint8_t> EncodeEr1Reply(std::uint8_t status, std::span<const std::uint8_t> data);
/// Reply carrying a big-endian value in `data_bytes` (2 or 4) bytes.
std::vector<std::uint8_t> EncodeEr1ValueReply(std::uint8_t status, std::int32_t value,
                                              int data_bytes);
/// Decodes the reply to `opcode`. Throws Er1Error(kShortReply) when the length differs from
/// Er1ReplyBytes(opcode) and Er1Error(kChecksum) when the checksum is wrong; the text
/// gives the bytes in hex.
Er1Reply DecodeEr1Reply(Er1Opcode opcode, std::span<const std::uint8_t> bytes);

/// "00 71 00 8f".
std::string ToHex(std::span<const std::uint8_t> bytes);

}  // namespace nbv::hw
