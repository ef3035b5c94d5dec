#include "crtp/crazyradio_reply.h"

#include <gtest/gtest.h>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::Hex;

TEST(CrazyradioReply, AckWithPayload) {
  // Status 0x31: ack (bit 0), power detector clear, 3 retries (bits 4-7); then the copter's packet.
  const DecodeResult<RadioReply> reply = DecodeRadioReply(AsSpan(Hex("31 D1 00 0C")));
  ASSERT_TRUE(reply.ok());
  EXPECT_TRUE(reply.value().ack);
  EXPECT_FALSE(reply.value().power_detector);
  EXPECT_EQ(reply.value().retry_count, 3);
  EXPECT_EQ(reply.value().payload, Hex("D1 00 0C"));
}

TEST(CrazyradioReply, StatusBits) {
  const DecodeResult<RadioReply> reply = DecodeRadioReply(AsSpan(Hex("F3")));
  ASSERT_TRUE(reply.ok());
  EXPECT_TRUE(reply.value().ack);
  EXPECT_TRUE(reply.value().power_detector);
  EXPECT_EQ(reply.value().retry_count, 15);
  EXPECT_TRUE(reply.value().payload.empty());
  const DecodeResult<RadioReply> lost = DecodeRadioReply(AsSpan(Hex("00")));
  ASSERT_TRUE(lost.ok());
  EXPECT_FALSE(lost.value().ack);
  EXPECT_EQ(lost.value().retry_count, 0);
}

TEST(CrazyradioReply, RefusesEmptyAndOversize) {
  EXPECT_EQ(DecodeRadioReply(ByteSpan{}).error().code, DecodeErrorCode::kTooShort);
  const std::vector<uint8_t> largest(33, 0x01);
  EXPECT_TRUE(DecodeRadioReply(AsSpan(largest)).ok());
  const std::vector<uint8_t> oversize(34, 0x01);
  EXPECT_EQ(DecodeRadioReply(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
}

}  // namespace
}  // namespace skyshield::crtp
