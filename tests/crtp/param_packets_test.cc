#include "crtp/param_packets.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::ExpectByteRefused;
using testing::ExpectFixedLayoutRefusals;
using testing::Hex;

const auto kDecodeInfoReply = [](ByteSpan b) { return DecodeParamTocInfoReply(b); };
const auto kDecodeItemRequest = [](ByteSpan b) { return DecodeParamTocItemRequest(b); };
const auto kDecodeItemReply = [](ByteSpan b) { return DecodeParamTocItemReply(b); };
const auto kDecodeReadRequest = [](ByteSpan b) { return DecodeParamReadRequest(b); };
const auto kDecodeReadReplyFloat = [](ByteSpan b) { return DecodeParamReadReply(b, ParamValueType::kFloat); };
const auto kDecodeWriteU16 = [](ByteSpan b) { return DecodeParamWrite(b, ParamValueType::kUint16); };
const auto kDecodeWriteReplyFloat = [](ByteSpan b) { return DecodeParamWriteReply(b, ParamValueType::kFloat); };

const char* const kItemReplyHex = "20 02 0300 48 6B6600 6D6F646500";  // id 3, uint8 | read-only, "kf" "mode"

TEST(ParamTypes, SizesAndRange) {
  EXPECT_EQ(ParamValueSize(ParamValueType::kInt8), 1u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kInt16), 2u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kInt32), 4u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kInt64), 8u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kFp16), 2u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kFloat), 4u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kDouble), 8u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kUint8), 1u);
  EXPECT_EQ(ParamValueSize(ParamValueType::kUint64), 8u);
  EXPECT_THROW(ParamValueSize(static_cast<ParamValueType>(0x04)), std::invalid_argument);
  EXPECT_THROW(ParamValueSize(static_cast<ParamValueType>(0x0C)), std::invalid_argument);
  EXPECT_FALSE(IsParamValueType(0x04));
  EXPECT_TRUE(IsParamValueType(0x0B));
  EXPECT_FALSE(IsParamValueType(0x0F));
}

TEST(ParamValues, Vectors) {
  EXPECT_EQ(EncodeParamValue(ParamValueType::kInt8, -128), Hex("80"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kUint16, 500), Hex("F401"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kInt32, -2), Hex("FEFFFFFF"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kInt64, -1), Hex("FFFFFFFFFFFFFFFF"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kUint64, 258), Hex("0201000000000000"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kFp16, 1.0), Hex("003C"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kFloat, 0.5), Hex("0000003F"));
  EXPECT_EQ(EncodeParamValue(ParamValueType::kDouble, 1.0), Hex("000000000000F03F"));
  for (uint8_t t : {0x00, 0x01, 0x02, 0x03, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B}) {
    const auto type = static_cast<ParamValueType>(t);
    const std::vector<uint8_t> bytes = EncodeParamValue(type, 100);
    double value = 0;
    ASSERT_TRUE(DecodeParamValue(type, bytes.data(), &value));
    EXPECT_EQ(value, 100) << int{t};
  }
}

TEST(ParamValues, EncoderPreconditions) {
  EXPECT_THROW(EncodeParamValue(ParamValueType::kUint8, 256), std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kUint8, -1), std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kInt16, 0.5), std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kInt64, 1e17), std::invalid_argument);  // beyond 2^53
  EXPECT_THROW(EncodeParamValue(ParamValueType::kFloat, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kFloat, 1e39), std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kFp16, 70000), std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(ParamValueType::kDouble, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(EncodeParamValue(static_cast<ParamValueType>(0x04), 1), std::invalid_argument);
}

TEST(ParamToc, InfoRequestAndReply) {
  EXPECT_EQ(EncodeParamTocInfoRequest(), Hex("2C 03"));
  const std::vector<uint8_t> reply = Hex("20 03 0001 78563412");  // 256 parameters, CRC 0x12345678
  const DecodeResult<ParamTocInfo> info = DecodeParamTocInfoReply(AsSpan(reply));
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info.value().parameter_count, 256);
  EXPECT_EQ(info.value().crc, 0x12345678u);
  EXPECT_EQ(EncodeParamTocInfoReply(info.value()), Hex("2C 03 0001 78563412"));
  ExpectFixedLayoutRefusals(kDecodeInfoReply, reply);
  ExpectByteRefused(kDecodeInfoReply, reply, 1, 0x02, DecodeErrorCode::kWrongType);
  // The log TOC's 9-byte info reply on the param port is too long.
  EXPECT_EQ(DecodeParamTocInfoReply(AsSpan(Hex("20 03 0001 78563412 10 80"))).error().code, DecodeErrorCode::kTooLong);
}

TEST(ParamToc, ItemRequest) {
  EXPECT_EQ(EncodeParamTocItemRequest(0x0304), Hex("2C 02 0403"));
  EXPECT_EQ(DecodeParamTocItemRequest(AsSpan(Hex("2C 02 0403"))).value(), 0x0304);
  ExpectFixedLayoutRefusals(kDecodeItemRequest, Hex("2C 02 0403"));
}

TEST(ParamToc, ItemReply) {
  const DecodeResult<ParamTocItem> item = DecodeParamTocItemReply(AsSpan(Hex(kItemReplyHex)));
  ASSERT_TRUE(item.ok()) << item.error().message;
  EXPECT_EQ(item.value().id, 3);
  EXPECT_EQ(item.value().type, ParamValueType::kUint8);
  EXPECT_TRUE(item.value().read_only);
  EXPECT_FALSE(item.value().core);
  EXPECT_FALSE(item.value().extended);
  EXPECT_EQ(item.value().group, "kf");
  EXPECT_EQ(item.value().name, "mode");
  EXPECT_EQ(EncodeParamTocItemReply(item.value()), Hex("2C 02 0300 48 6B6600 6D6F646500"));
  // float | core | extended: 0x06 | 0x20 | 0x10 = 0x36.
  const DecodeResult<ParamTocItem> flags = DecodeParamTocItemReply(AsSpan(Hex("20 02 0100 36 6100 6200")));
  ASSERT_TRUE(flags.ok());
  EXPECT_EQ(flags.value().type, ParamValueType::kFloat);
  EXPECT_TRUE(flags.value().core);
  EXPECT_TRUE(flags.value().extended);
  EXPECT_FALSE(flags.value().read_only);
}

TEST(ParamToc, ItemReplyRefusals) {
  ExpectFixedLayoutRefusals(kDecodeItemReply, Hex(kItemReplyHex));
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 4, 0x88, DecodeErrorCode::kInvalidField);  // group bit
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 4, 0x04, DecodeErrorCode::kInvalidField);  // 1-byte float
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 4, 0x0E, DecodeErrorCode::kInvalidField);
  EXPECT_EQ(DecodeParamTocItemReply(AsSpan(Hex("20 02"))).error().code, DecodeErrorCode::kTooShort);
  EXPECT_THROW(EncodeParamTocItemReply(ParamTocItem{1, static_cast<ParamValueType>(4), false, false, false, "g", "n"}),
               std::invalid_argument);
  EXPECT_THROW(EncodeParamTocItemReply(ParamTocItem{1, ParamValueType::kFloat, false, false, false, "g", ""}),
               std::invalid_argument);
  EXPECT_THROW(EncodeParamTocItemReply(
                   ParamTocItem{1, ParamValueType::kFloat, false, false, false, "abcdefghijkl", "abcdefghijklm"}),
               std::invalid_argument);
}

TEST(ParamRead, RequestAndReply) {
  EXPECT_EQ(EncodeParamReadRequest(7), Hex("2D 0700"));
  EXPECT_EQ(DecodeParamReadRequest(AsSpan(Hex("2D 0700"))).value(), 7);
  ExpectFixedLayoutRefusals(kDecodeReadRequest, Hex("2D 0700"));

  const std::vector<uint8_t> reply = Hex("21 0700 00 0000003F");  // id 7, status 0, float 0.5
  const DecodeResult<ParamReadReply> read = DecodeParamReadReply(AsSpan(reply), ParamValueType::kFloat);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read.value().id, 7);
  EXPECT_EQ(read.value().status, kParamStatusOk);
  EXPECT_EQ(read.value().value, 0.5);
  EXPECT_EQ(EncodeParamReadReply(7, ParamValueType::kFloat, 0.5), Hex("2D 0700 00 0000003F"));

  const DecodeResult<ParamReadReply> u8 = DecodeParamReadReply(AsSpan(Hex("21 0700 00 02")), ParamValueType::kUint8);
  ASSERT_TRUE(u8.ok());
  EXPECT_EQ(u8.value().value, 2);

  const DecodeResult<ParamReadReply> missing = DecodeParamReadReply(AsSpan(Hex("21 0700 02")), ParamValueType::kFloat);
  ASSERT_TRUE(missing.ok());
  EXPECT_EQ(missing.value().status, kParamStatusNotFound);
}

TEST(ParamRead, ReplyRefusals) {
  const std::vector<uint8_t> reply = Hex("21 0700 00 0000003F");
  // Every cut is refused except the 4-byte [id][status] shape, which with status 0 is also refused.
  ExpectFixedLayoutRefusals(kDecodeReadReplyFloat, reply);
  EXPECT_EQ(kDecodeReadReplyFloat(AsSpan(Hex("21 0700 00 0000807F"))).error().code,
            DecodeErrorCode::kInvalidField);  // +inf
  EXPECT_EQ(DecodeParamReadReply(AsSpan(Hex("21 0700 02 00")), ParamValueType::kFloat).error().code,
            DecodeErrorCode::kTooLong);  // an error status carries no value
  EXPECT_EQ(DecodeParamReadReply(AsSpan(reply), static_cast<ParamValueType>(4)).error().code,
            DecodeErrorCode::kInvalidField);
}

TEST(ParamWrite, RequestVectorAndRoundTrip) {
  EXPECT_EQ(EncodeParamWrite(7, ParamValueType::kUint16, 500), Hex("2E 0700 F401"));
  EXPECT_EQ(EncodeParamWrite(0x1234, ParamValueType::kFloat, 1.0), Hex("2E 3412 0000803F"));
  EXPECT_THROW(EncodeParamWrite(7, ParamValueType::kUint16, 70000), std::invalid_argument);
  const DecodeResult<ParamWrite> write = DecodeParamWrite(AsSpan(Hex("2E 0700 F401")), ParamValueType::kUint16);
  ASSERT_TRUE(write.ok());
  EXPECT_EQ(write.value().id, 7);
  EXPECT_EQ(write.value().value, 500);
  ExpectFixedLayoutRefusals(kDecodeWriteU16, Hex("2E 0700 F401"));
}

TEST(ParamWrite, Reply) {
  const std::vector<uint8_t> echo = Hex("22 3412 0000803F");
  const DecodeResult<ParamWriteReply> reply = DecodeParamWriteReply(AsSpan(echo), ParamValueType::kFloat);
  ASSERT_TRUE(reply.ok());
  EXPECT_EQ(reply.value().id, 0x1234);
  EXPECT_TRUE(reply.value().found);
  EXPECT_EQ(reply.value().value, 1.0);

  const DecodeResult<ParamWriteReply> missing =
      DecodeParamWriteReply(AsSpan(Hex("22 3412 02")), ParamValueType::kFloat);
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(missing.value().found);
  EXPECT_EQ(missing.value().id, 0x1234);

  // For a 1-byte type the not-found reply and the echo of 2 are the same bytes.
  const DecodeResult<ParamWriteReply> ambiguous =
      DecodeParamWriteReply(AsSpan(Hex("22 3412 02")), ParamValueType::kUint8);
  ASSERT_TRUE(ambiguous.ok());
  EXPECT_TRUE(ambiguous.value().found);
  EXPECT_EQ(ambiguous.value().value, 2);
}

TEST(ParamWrite, ReplyRefusals) {
  const std::vector<uint8_t> echo = Hex("22 3412 0000803F");
  // Truncations other than the 3-byte not-found shape (whose third byte here, 0x00, is not PARAM_NOT_FOUND).
  ExpectFixedLayoutRefusals(kDecodeWriteReplyFloat, echo);
  EXPECT_EQ(DecodeParamWriteReply(AsSpan(Hex("22 3412 05")), ParamValueType::kFloat).error().code,
            DecodeErrorCode::kInvalidField);
}

}  // namespace
}  // namespace skyshield::crtp
