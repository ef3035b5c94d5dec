#include "crtp/crtp_packet.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::Hex;

TEST(CrtpHeader, HostSetsLinkBits) {
  EXPECT_EQ(EncodeHeader(3, 0), 0x3C);
  EXPECT_EQ(EncodeHeader(7, 1), 0x7D);
  EXPECT_EQ(EncodeHeader(5, 2), 0x5E);
  EXPECT_EQ(EncodeHeader(0, 0), 0x0C);
  EXPECT_EQ(EncodeHeader(15, 3), 0xFF);
}

TEST(CrtpHeader, RefusesPortAndChannelOutOfRange) {
  EXPECT_THROW(EncodeHeader(16, 0), std::invalid_argument);
  EXPECT_THROW(EncodeHeader(0, 4), std::invalid_argument);
}

TEST(CrtpPacket, EncodesHeaderThenPayload) {
  EXPECT_EQ(EncodePacket(Port::kLog, 1, Hex("05")), Hex("5D 05"));
  EXPECT_EQ(EncodePacket(13, 1, Hex("")), Hex("DD"));
  const std::vector<uint8_t> full(30, 0xAB);
  const std::vector<uint8_t> packet = EncodePacket(Port::kLink, 0, full);
  ASSERT_EQ(packet.size(), 31u);
  EXPECT_EQ(packet[0], 0xFC);
}

TEST(CrtpPacket, RefusesPayloadOver30Bytes) {
  EXPECT_THROW(EncodePacket(Port::kLink, 0, std::vector<uint8_t>(31, 0)), std::invalid_argument);
  EXPECT_THROW(EncodePacket(2, 0, nullptr, 3), std::invalid_argument);
}

TEST(CrtpPacket, DecodeMasksLinkBits) {
  for (uint8_t header : {0x30, 0x34, 0x38, 0x3C}) {
    const std::vector<uint8_t> bytes{header, 0x01, 0x02};
    const DecodeResult<CrtpFrame> frame = DecodeFrame(AsSpan(bytes));
    ASSERT_TRUE(frame.ok());
    EXPECT_EQ(frame.value().port, 3);
    EXPECT_EQ(frame.value().channel, 0);
    ASSERT_EQ(frame.value().payload.size, 2u);
    EXPECT_EQ(frame.value().payload.data, bytes.data() + 1);
  }
  const std::vector<uint8_t> reply = Hex("D1 00 0C");
  ASSERT_TRUE(DecodeFrame(AsSpan(reply)).ok());
  EXPECT_EQ(DecodeFrame(AsSpan(reply)).value().port, 13);
  EXPECT_EQ(DecodeFrame(AsSpan(reply)).value().channel, 1);
}

TEST(CrtpPacket, DecodeRefusesEmptyAndOversize) {
  const DecodeResult<CrtpFrame> empty = DecodeFrame(ByteSpan{});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, DecodeErrorCode::kTooShort);
  const std::vector<uint8_t> bytes(32, 0x3C);
  const DecodeResult<CrtpFrame> oversize = DecodeFrame(AsSpan(bytes));
  ASSERT_FALSE(oversize.ok());
  EXPECT_EQ(oversize.error().code, DecodeErrorCode::kOversize);
  const std::vector<uint8_t> largest(31, 0x3C);
  EXPECT_TRUE(DecodeFrame(AsSpan(largest)).ok());
}

TEST(CrtpPacket, NullPacket) {
  EXPECT_EQ(EncodeNullPacket(), Hex("FF"));
  EXPECT_TRUE(IsNullPacket(AsSpan(Hex("FF"))));
  EXPECT_TRUE(IsNullPacket(AsSpan(Hex("F3"))));  // the copter's null packet, link bits clear
  EXPECT_FALSE(IsNullPacket(AsSpan(Hex("FC"))));
  EXPECT_FALSE(IsNullPacket(ByteSpan{}));
  const DecodeResult<CrtpFrame> frame = DecodeFrame(AsSpan(Hex("FF")));
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(frame.value().port, 15);
  EXPECT_EQ(frame.value().channel, 3);
  EXPECT_EQ(frame.value().payload.size, 0u);
}

TEST(CrtpPacket, DecodePayloadChecksPortAndChannel) {
  const std::vector<uint8_t> bytes = Hex("5D 05");
  EXPECT_TRUE(DecodePayload(AsSpan(bytes), Port::kLog, 1, "x").ok());
  EXPECT_EQ(DecodePayload(AsSpan(bytes), Port::kParam, 1, "x").error().code, DecodeErrorCode::kWrongPort);
  EXPECT_EQ(DecodePayload(AsSpan(bytes), Port::kLog, 2, "x").error().code, DecodeErrorCode::kWrongChannel);
  EXPECT_NE(DecodePayload(AsSpan(bytes), Port::kLog, 2, "my packet").error().message.find("my packet"),
            std::string::npos);
}

TEST(DecodeErrorCode, HasNames) {
  EXPECT_STREQ(DecodeErrorCodeName(DecodeErrorCode::kTooShort), "too short");
  EXPECT_STREQ(DecodeErrorCodeName(DecodeErrorCode::kWrongChannel), "wrong channel");
}

}  // namespace
}  // namespace skyshield::crtp
