#include "nbv/hw/er1_protocol.h"

#include <numeric>
#include <vector>

#include <gtest/gtest.h>

namespace nbv::hw {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The documented example (shared/reference/hardware.md): GetVersion on axis 0.
TEST(Er1Protocol, GetVersionOnAxisZeroIsTheDocumentedBytes) {
  EXPECT_EQ(EncodeEr1Command({kEr1LeftAxis, Er1Opcode::kGetVersion, 0}),
            (Bytes{0x00, 0x71, 0x00, 0x8F}));
  // Axis 1 shifts the checksum by one.
  EXPECT_EQ(EncodeEr1Command({kEr1RightAxis, Er1Opcode::kGetVersion, 0}),
            (Bytes{0x01, 0x70, 0x00, 0x8F}));
}

TEST(Er1Protocol, ArgumentsAreBigEndianWithTheirOpcodesWidth) {
  // SETVEL carries 4 bytes, MSB first; checksum = 0x100 - sum of the other bytes.
  const Bytes setvel = EncodeEr1Command({kEr1RightAxis, Er1Opcode::kSetVel, 0x01020304});
  ASSERT_EQ(setvel.size(), 8u);
  EXPECT_EQ((Bytes(setvel.begin() + 2, setvel.end())),
            (Bytes{0x00, 0x11, 0x01, 0x02, 0x03, 0x04}));
  const unsigned others = 0x01 + 0x00 + 0x11 + 0x01 + 0x02 + 0x03 + 0x04;
  EXPECT_EQ(setvel[1], static_cast<std::uint8_t>(0x100 - others));
  // A negative velocity is two's complement.
  const Bytes negative = EncodeEr1Command({0, Er1Opcode::kSetVel, -2});
  EXPECT_EQ((Bytes(negative.begin() + 4, negative.end())), (Bytes{0xFF, 0xFF, 0xFF, 0xFE}));
  // SETMOTORCMD carries 2 bytes: Player's 0x6590.
  const Bytes motor = EncodeEr1Command({0, Er1Opcode::kSetMotorCmd, 0x6590});
  EXPECT_EQ(motor, (Bytes{0x00, static_cast<std::uint8_t>(0x100 - (0x77 + 0x65 + 0x90) % 256),
                          0x00, 0x77, 0x65, 0x90}));
  EXPECT_THROW(EncodeEr1Command({0, Er1Opcode::kSetMotorCmd, 0x10000}), std::invalid_argument);
}

TEST(Er1Protocol, EveryEncodedCommandSumsToZeroAndDecodesBack) {
  for (const Er1Command c : {Er1Command{0, Er1Opcode::kReset, 0},
                             Er1Command{1, Er1Opcode::kSetAccel, 0x7E},
                             Er1Command{0, Er1Opcode::kSetVel, -85690},
                             Er1Command{1, Er1Opcode::kResetEventStatus, 0x0700},
                             Er1Command{0, Er1Opcode::kSetProfileMode, 1}}) {
    const Bytes packet = EncodeEr1Command(c);
    EXPECT_EQ(std::accumulate(packet.begin(), packet.end(), 0u) % 256, 0u) << c.ToString();
    EXPECT_EQ(packet.size(), static_cast<std::size_t>(4 + Er1ArgumentBytes(c.opcode)));
    EXPECT_EQ(DecodeEr1Command(packet), c);
  }
}

TEST(Er1Protocol, CommandWithBadChecksumIsRejected) {
  Bytes packet = EncodeEr1Command({0, Er1Opcode::kSetVel, 1000});
  packet[5] ^= 0x01;
  try {
    DecodeEr1Command(packet);
    FAIL() << "accepted a corrupted command";
  } catch (const Er1Error& e) {
    EXPECT_EQ(e.fault(), Er1Fault::kChecksum);
  }
  EXPECT_THROW(DecodeEr1Command(Bytes{0x00, 0x00, 0x00, 0x42}), Er1Error);  // unknown opcode
}

TEST(Er1Protocol, ReplyLengthsFollowTheOpcode) {
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kSetVel), 2);
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kUpdate), 2);
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kGetEventStatus), 4);
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kGetVersion), 6);
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kGetCmdPos), 6);
  EXPECT_EQ(Er1ReplyBytes(Er1Opcode::kReadAnalog), 6);
}

TEST(Er1Protocol, PositionReplyDecodesAsBigEndianInt32) {
  // 0xFFFFFF9C = -100, status 0: checksum makes the six bytes sum to zero.
  const Bytes reply = {0x00, 0x00, 0xFF, 0xFF, 0xFF, 0x9C};
  Bytes valid = reply;
  valid[1] = static_cast<std::uint8_t>(0x100 - (0xFF * 3 + 0x9C) % 256);
  EXPECT_EQ(EncodeEr1ValueReply(0x00, -100, 4), valid);
  EXPECT_EQ(DecodeEr1Reply(Er1Opcode::kGetCmdPos, valid).Value(), -100);
  EXPECT_EQ(DecodeEr1Reply(Er1Opcode::kGetCmdPos, EncodeEr1ValueReply(0, 123456789, 4)).Value(),
            123456789);
}

TEST(Er1Protocol, ReplyWithBadChecksumOrLengthIsRejected) {
  Bytes reply = EncodeEr1ValueReply(0x00, 4242, 4);
  reply[3] ^= 0x10;
  try {
    DecodeEr1Reply(Er1Opcode::kGetCmdPos, reply);
    FAIL() << "accepted a corrupted reply";
  } catch (const Er1Error& e) {
    EXPECT_EQ(e.fault(), Er1Fault::kChecksum);
    EXPECT_NE(std::string(e.what()).find("GETCMDPOS"), std::string::npos) << e.what();
  }
  try {
    DecodeEr1Reply(Er1Opcode::kGetCmdPos, EncodeEr1Reply(0x00, {}));
    FAIL() << "accepted a 2-byte reply to a position query";
  } catch (const Er1Error& e) {
    EXPECT_EQ(e.fault(), Er1Fault::kShortReply);
  }
}

}  // namespace
}  // namespace nbv::hw
