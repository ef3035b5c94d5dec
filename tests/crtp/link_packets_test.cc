#include "crtp/link_packets.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::ExpectByteRefused;
using testing::ExpectEveryTruncationRefused;
using testing::ExpectFixedLayoutRefusals;
using testing::ExpectOtherHeadersRefused;
using testing::Hex;

const auto kDecodeEcho = [](ByteSpan b) { return DecodeLinkEcho(b); };
const auto kDecodeSource = [](ByteSpan b) { return DecodeLinkSourceReply(b); };
const auto kDecodeProtocol = [](ByteSpan b) { return DecodeProtocolVersionReply(b); };
const auto kDecodeFirmware = [](ByteSpan b) { return DecodeFirmwareVersionReply(b); };

std::vector<uint8_t> SourceReply() {
  std::vector<uint8_t> bytes(31, 0);
  bytes[0] = 0xF1;
  std::memcpy(bytes.data() + 1, kLinkSourceText, std::strlen(kLinkSourceText));
  return bytes;
}

TEST(LinkService, Echo) {
  EXPECT_EQ(EncodeLinkEcho(Hex("010203")), Hex("FC 010203"));
  EXPECT_EQ(EncodeLinkEcho({}), Hex("FC"));
  EXPECT_THROW(EncodeLinkEcho(std::vector<uint8_t>(31, 0)), std::invalid_argument);
  const DecodeResult<std::vector<uint8_t>> echo = DecodeLinkEcho(AsSpan(Hex("F0 010203")));
  ASSERT_TRUE(echo.ok());
  EXPECT_EQ(echo.value(), Hex("010203"));
  EXPECT_TRUE(DecodeLinkEcho(AsSpan(Hex("F0"))).ok());
  EXPECT_FALSE(DecodeLinkEcho(ByteSpan{}).ok());
  ExpectOtherHeadersRefused(kDecodeEcho, Hex("F0 010203"));
  std::vector<uint8_t> oversize(32, 0xF0);
  EXPECT_EQ(DecodeLinkEcho(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
}

TEST(LinkService, SourceAndSink) {
  EXPECT_EQ(EncodeLinkSourceRequest(), Hex("FD"));
  EXPECT_EQ(EncodeLinkSink(Hex("AA")), Hex("FE AA"));
  EXPECT_THROW(EncodeLinkSink(std::vector<uint8_t>(31, 0)), std::invalid_argument);
  const DecodeResult<std::vector<uint8_t>> source = DecodeLinkSourceReply(AsSpan(SourceReply()));
  ASSERT_TRUE(source.ok());
  ASSERT_EQ(source.value().size(), 30u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(source.value().data())), "Bitcraze Crazyflie");
  ExpectEveryTruncationRefused(kDecodeSource, SourceReply());
  ExpectOtherHeadersRefused(kDecodeSource, SourceReply());
  std::vector<uint8_t> oversize = SourceReply();
  oversize.push_back(0);
  EXPECT_EQ(DecodeLinkSourceReply(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
}

TEST(PlatformService, ProtocolVersion) {
  EXPECT_EQ(EncodeProtocolVersionRequest(), Hex("DD 00"));
  EXPECT_EQ(EncodeProtocolVersionReply(12), Hex("DD 00 0C000000"));
  const std::vector<uint8_t> reply = Hex("D1 00 0C000000");  // CRTP_PROTOCOL_VERSION 12 as a 4-byte int
  ASSERT_TRUE(DecodeProtocolVersionReply(AsSpan(reply)).ok());
  EXPECT_EQ(DecodeProtocolVersionReply(AsSpan(reply)).value(), 12);
  ExpectFixedLayoutRefusals(kDecodeProtocol, reply);
  EXPECT_FALSE(DecodeProtocolVersionReply(AsSpan(Hex("D1 00 0C00"))).ok());
  ExpectByteRefused(kDecodeProtocol, reply, 1, 0x01, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodeProtocol, reply, 3, 0x01, DecodeErrorCode::kInvalidField);  // 268
}

TEST(PlatformService, FirmwareVersion) {
  EXPECT_EQ(EncodeFirmwareVersionRequest(), Hex("DD 01"));
  const std::vector<uint8_t> reply = Hex("D1 01 323032342E32");  // "2024.2", no NUL (platformservice.c)
  ASSERT_TRUE(DecodeFirmwareVersionReply(AsSpan(reply)).ok());
  EXPECT_EQ(DecodeFirmwareVersionReply(AsSpan(reply)).value(), "2024.2");
  EXPECT_EQ(DecodeFirmwareVersionReply(AsSpan(Hex("D1 01 3200 33"))).value(), "2");
  EXPECT_EQ(DecodeFirmwareVersionReply(AsSpan(Hex("D1 01"))).value(), "");
  EXPECT_EQ(EncodeFirmwareVersionReply("2024.2"), Hex("DD 01 323032342E32"));
  EXPECT_EQ(EncodeFirmwareVersionReply(std::string(40, 'a')).size(), 31u);  // cut at 29 characters
  EXPECT_THROW(EncodeFirmwareVersionReply(std::string("a\0b", 3)), std::invalid_argument);
  EXPECT_FALSE(DecodeFirmwareVersionReply(AsSpan(Hex("D1"))).ok());
  EXPECT_FALSE(DecodeFirmwareVersionReply(ByteSpan{}).ok());
  ExpectOtherHeadersRefused(kDecodeFirmware, reply);
  ExpectByteRefused(kDecodeFirmware, reply, 1, 0x00, DecodeErrorCode::kWrongType);
  std::vector<uint8_t> oversize(32, 0x41);
  oversize[0] = 0xD1;
  oversize[1] = 0x01;
  EXPECT_EQ(DecodeFirmwareVersionReply(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
}

}  // namespace
}  // namespace skyshield::crtp
