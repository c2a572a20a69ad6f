#include "nbv/hw/er1_protocol.h"

#include <cstdio>
#include <sstream>

namespace nbv::hw {
namespace {

struct OpcodeInfo {
  Er1Opcode opcode;
  const char* name;
  int argument_bytes;
  int reply_bytes;
};

// Argument and reply sizes as Player's er1 driver sends and reads them.
constexpr OpcodeInfo kOpcodes[] = {
    {Er1Opcode::kNoop, "NOOP", 0, 2},
    {Er1Opcode::kSetVel, "SETVEL", 4, 2},
    {Er1Opcode::kUpdate, "UPDATE", 0, 2},
    {Er1Opcode::kGetCmdPos, "GETCMDPOS", 0, 6},
    {Er1Opcode::kGetEventStatus, "GETEVENTSTATUS", 0, 4},
    {Er1Opcode::kResetEventStatus, "RESETEVENTSTATUS", 2, 2},
    {Er1Opcode::kReset, "RESET", 0, 2},
    {Er1Opcode::kGetActualPos, "GETACTUALPOS", 0, 6},
    {Er1Opcode::kSetMotorCmd, "SETMOTORCMD", 2, 2},
    {Er1Opcode::kSetLimitSwitchMode, "SETLIMITSWITCHMODE", 2, 2},
    {Er1Opcode::kGetVersion, "GETVERSION", 0, 6},
    {Er1Opcode::kSetAccel, "SETACCEL", 4, 2},
    {Er1Opcode::kSetDecel, "SETDECEL", 4, 2},
    {Er1Opcode::kSetProfileMode, "SETPROFILEMODE", 2, 2},
    {Er1Opcode::kSetStopMode, "SETSTOPMODE", 2, 2},
    {Er1Opcode::kReadAnalog, "READANALOG", 2, 6},
};

const OpcodeInfo* Find(std::uint8_t opcode) {
  for (const OpcodeInfo& info : kOpcodes) {
    if (static_cast<std::uint8_t>(info.opcode) == opcode) return &info;
  }
  return nullptr;
}

const OpcodeInfo& Info(Er1Opcode opcode) {
  const OpcodeInfo* info = Find(static_cast<std::uint8_t>(opcode));
  if (info == nullptr) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "unknown ER-1 opcode 0x%02x",
                  static_cast<unsigned>(opcode));
    throw std::invalid_argument(buf);
  }
  return *info;
}

std::int32_t BigEndian(std::span<const std::uint8_t> bytes) {
  std::uint32_t value = 0;
  for (std::uint8_t b : bytes) value = (value << 8) | b;
  if (bytes.size() == 2) return static_cast<std::int16_t>(value & 0xFFFF);
  return static_cast<std::int32_t>(value);
}

}  // namespace

std::string ToString(Er1Fault fault) {
  switch (fault) {
    case Er1Fault::kTimeout: return "timeout";
    case Er1Fault::kShortReply: return "short reply";
    case Er1Fault::kChecksum: return "checksum";
    case Er1Fault::kDisconnected: return "disconnected";
    case Er1Fault::kIo: return "i/o";
    case Er1Fault::kProtocol: return "protocol";
  }
  return "unknown";
}

bool IsKnownEr1Opcode(std::uint8_t opcode) { return Find(opcode) != nullptr; }
int Er1ArgumentBytes(Er1Opcode opcode) { return Info(opcode).argument_bytes; }
int Er1ReplyBytes(Er1Opcode opcode) { return Info(opcode).reply_bytes; }
std::string Er1OpcodeName(Er1Opcode opcode) { return Info(opcode).name; }

std::uint8_t Er1Checksum(std::span<const std::uint8_t> packet) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < packet.size(); ++i) {
    if (i != 1) sum += packet[i];
  }
  return static_cast<std::uint8_t>(0x100 - (sum & 0xFF));
}

bool Er1ChecksumOk(std::span<const std::uint8_t> packet) {
  unsigned sum = 0;
  for (std::uint8_t b : packet) sum += b;
  return (sum & 0xFF) == 0;
}

std::string Er1Command::ToString() const {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%s(axis %u, arg %d)", Er1OpcodeName(opcode).c_str(),
                static_cast<unsigned>(address), argument);
  return buf;
}

std::vector<std::uint8_t> EncodeEr1Command(const Er1Command& command) {
  const OpcodeInfo& info = Info(command.opcode);
  if (info.argument_bytes == 2 && (command.argument < -32768 || command.argument > 0xFFFF)) {
    throw std::invalid_argument("ER-1 " + std::string(info.name) + ": argument " +
                                std::to_string(command.argument) +
                                " does not fit in its 2 argument bytes");
  }
  std::vector<std::uint8_t> packet = {command.address, 0x00, 0x00,
                                      static_cast<std::uint8_t>(command.opcode)};
  const auto value = static_cast<std::uint32_t>(command.argument);
  for (int i = info.argument_bytes - 1; i >= 0; --i) {
    packet.push_back(static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF));
  }
  packet[1] = Er1Checksum(packet);
  return packet;
}

Er1Command DecodeEr1Command(std::span<const std::uint8_t> packet) {
  if (packet.size() < 4) {
    throw Er1Error(Er1Fault::kProtocol, "ER-1 command too short: " + ToHex(packet));
  }
  const OpcodeInfo* info = Find(packet[3]);
  if (info == nullptr || packet[2] != 0x00) {
    throw Er1Error(Er1Fault::kProtocol, "ER-1 command with unknown opcode: " + ToHex(packet));
  }
  if (packet.size() != static_cast<std::size_t>(4 + info->argument_bytes)) {
    throw Er1Error(Er1Fault::kProtocol, "ER-1 " + std::string(info->name) + " command has " +
                                            std::to_string(packet.size()) + " bytes, expected " +
                                            std::to_string(4 + info->argument_bytes) + ": " +
                                            ToHex(packet));
  }
  if (!Er1ChecksumOk(packet)) {
    throw Er1Error(Er1Fault::kChecksum, "ER-1 command with bad checksum: " + ToHex(packet));
  }
  Er1Command command;
  command.address = packet[0];
  command.opcode = info->opcode;
  command.argument = info->argument_bytes == 0 ? 0 : BigEndian(packet.subspan(4));
  return command;
}

std::int32_t Er1Reply::Value() const {
  if (data.size() != 2 && data.size() != 4) {
    throw Er1Error(Er1Fault::kProtocol,
                   "ER-1 reply carries " + std::to_string(data.size()) + " data bytes, no value");
  }
  return BigEndian(data);
}

std::vector<std::uint8_t> EncodeEr1Reply(std::uint8_t status,
                                         std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> reply(2 + data.size(), 0x00);
  reply[0] = status;
  for (std::size_t i = 0; i < data.size(); ++i) reply[2 + i] = data[i];
  reply[1] = Er1Checksum(reply);
  return reply;
}

std::vector<std::uint8_t> EncodeEr1ValueReply(std::uint8_t status, std::int32_t value,
                                              int data_bytes) {
  std::vector<std::uint8_t> data;
  const auto v = static_cast<std::uint32_t>(value);
  for (int i = data_bytes - 1; i >= 0; --i) {
    data.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
  }
  return EncodeEr1Reply(status, data);
}

Er1Reply DecodeEr1Reply(Er1Opcode opcode, std::span<const std::uint8_t> bytes) {
  const OpcodeInfo& info = Info(opcode);
  if (bytes.size() != static_cast<std::size_t>(info.reply_bytes)) {
    throw Er1Error(Er1Fault::kShortReply,
                   "ER-1 reply to " + std::string(info.name) + " has " +
                       std::to_string(bytes.size()) + " bytes, expected " +
                       std::to_string(info.reply_bytes) + ": [" + ToHex(bytes) + "]");
  }
  if (!Er1ChecksumOk(bytes)) {
    throw Er1Error(Er1Fault::kChecksum, "ER-1 reply to " + std::string(info.name) +
                                            " fails its checksum (bytes must sum to 0 mod "
                                            "256): [" + ToHex(bytes) + "]");
  }
  Er1Reply reply;
  reply.status = bytes[0];
  reply.data.assign(bytes.begin() + 2, bytes.end());
  return reply;
}

std::string ToHex(std::span<const std::uint8_t> bytes) {
  std::string out;
  char buf[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(buf, sizeof(buf), i == 0 ? "%02x" : " %02x", bytes[i]);
    out += buf;
  }
  return out;
}

}  // namespace nbv::hw
