#include "crtp/log_packets.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::DecodePrefix;
using testing::ExpectByteRefused;
using testing::ExpectEveryTruncationRefused;
using testing::ExpectFixedLayoutRefusals;
using testing::ExpectLongerRefused;
using testing::ExpectOtherHeadersRefused;
using testing::Hex;

const auto kDecodeInfoRequest = [](ByteSpan b) { return DecodeLogTocInfoRequest(b); };
const auto kDecodeInfoReply = [](ByteSpan b) { return DecodeLogTocInfoReply(b); };
const auto kDecodeItemRequest = [](ByteSpan b) { return DecodeLogTocItemRequest(b); };
const auto kDecodeItemReply = [](ByteSpan b) { return DecodeLogTocItemReply(b); };
const auto kDecodeCreate = [](ByteSpan b) { return DecodeLogCreateBlock(b); };
const auto kDecodeStart = [](ByteSpan b) { return DecodeLogStartBlock(b); };
const auto kDecodeStop = [](ByteSpan b) { return DecodeLogBlockCommand(b, LogControlCommand::kStopBlock); };
const auto kDecodeDelete = [](ByteSpan b) { return DecodeLogBlockCommand(b, LogControlCommand::kDeleteBlock); };
const auto kDecodeReset = [](ByteSpan b) { return DecodeLogReset(b); };
const auto kDecodeReply = [](ByteSpan b) { return DecodeLogControlReply(b); };
const auto kDecodeData = [](ByteSpan b) { return DecodeLogData(b); };

// The copter's replies have the link bits clear (0x50, 0x51, 0x52).
const char* const kInfoReplyHex = "50 03 2C01 EFBEADDE 10 80";  // 300 variables, CRC 0xDEADBEEF, 16 blocks, 128 ops
const char* const kItemReplyHex = "50 02 0500 07 706D00 7662617400";  // id 5, float, "pm" "vbat"
const char* const kCreateHex = "5D 06 01 07 1000 02 0302";  // block 1: float id 0x10, uint16 id 0x0203

TEST(LogTypes, SizesAndRange) {
  EXPECT_EQ(LogVariableSize(LogVariableType::kUint8), 1u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kUint16), 2u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kUint32), 4u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kInt8), 1u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kInt16), 2u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kInt32), 4u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kFloat), 4u);
  EXPECT_EQ(LogVariableSize(LogVariableType::kFp16), 2u);
  EXPECT_THROW(LogVariableSize(static_cast<LogVariableType>(0)), std::invalid_argument);
  EXPECT_THROW(LogVariableSize(static_cast<LogVariableType>(9)), std::invalid_argument);
  EXPECT_FALSE(IsLogVariableType(0));
  EXPECT_TRUE(IsLogVariableType(8));
  EXPECT_FALSE(IsLogVariableType(9));
}

TEST(LogToc, InfoRequest) {
  EXPECT_EQ(EncodeLogTocInfoRequest(), Hex("5C 03"));
  EXPECT_TRUE(DecodeLogTocInfoRequest(AsSpan(Hex("5C 03"))).ok());
  ExpectFixedLayoutRefusals(kDecodeInfoRequest, Hex("5C 03"));
  ExpectByteRefused(kDecodeInfoRequest, Hex("5C 03"), 1, 0x01, DecodeErrorCode::kWrongType);  // v1 info
}

TEST(LogToc, InfoReply) {
  const DecodeResult<LogTocInfo> info = DecodeLogTocInfoReply(AsSpan(Hex(kInfoReplyHex)));
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info.value().variable_count, 300);
  EXPECT_EQ(info.value().crc, 0xDEADBEEFu);
  EXPECT_EQ(info.value().max_blocks, 16);
  EXPECT_EQ(info.value().max_operations, 128);
  EXPECT_EQ(EncodeLogTocInfoReply(info.value()), Hex("5C 03 2C01 EFBEADDE 10 80"));
  ExpectFixedLayoutRefusals(kDecodeInfoReply, Hex(kInfoReplyHex));
  ExpectByteRefused(kDecodeInfoReply, Hex(kInfoReplyHex), 1, 0x02, DecodeErrorCode::kWrongType);
}

TEST(LogToc, ItemRequest) {
  EXPECT_EQ(EncodeLogTocItemRequest(0x0102), Hex("5C 02 0201"));
  EXPECT_EQ(EncodeLogTocItemRequest(0xFFFF), Hex("5C 02 FFFF"));
  ASSERT_TRUE(DecodeLogTocItemRequest(AsSpan(Hex("5C 02 0201"))).ok());
  EXPECT_EQ(DecodeLogTocItemRequest(AsSpan(Hex("5C 02 0201"))).value(), 0x0102);
  ExpectFixedLayoutRefusals(kDecodeItemRequest, Hex("5C 02 0201"));
  ExpectByteRefused(kDecodeItemRequest, Hex("5C 02 0201"), 1, 0x03, DecodeErrorCode::kWrongType);
}

TEST(LogToc, ItemReply) {
  const DecodeResult<LogTocItem> item = DecodeLogTocItemReply(AsSpan(Hex(kItemReplyHex)));
  ASSERT_TRUE(item.ok()) << item.error().message;
  EXPECT_EQ(item.value().id, 5);
  EXPECT_EQ(item.value().type, LogVariableType::kFloat);
  EXPECT_EQ(item.value().group, "pm");
  EXPECT_EQ(item.value().name, "vbat");
  EXPECT_EQ(EncodeLogTocItemReply(item.value()), Hex("5C 02 0500 07 706D00 7662617400"));
  // A variable outside any group: an empty group string.
  const DecodeResult<LogTocItem> ungrouped = DecodeLogTocItemReply(AsSpan(Hex("50 02 0000 01 00 7800")));
  ASSERT_TRUE(ungrouped.ok());
  EXPECT_EQ(ungrouped.value().group, "");
  EXPECT_EQ(ungrouped.value().name, "x");
}

TEST(LogToc, ItemReplyRefusals) {
  ExpectFixedLayoutRefusals(kDecodeItemReply, Hex(kItemReplyHex));
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 1, 0x03, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 4, 0x00, DecodeErrorCode::kInvalidField);  // type 0
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 4, 0x09, DecodeErrorCode::kInvalidField);  // type 9
  ExpectByteRefused(kDecodeItemReply, Hex(kItemReplyHex), 12, 0x41, DecodeErrorCode::kInvalidField);  // no NUL
  const DecodeResult<LogTocItem> out_of_range = DecodeLogTocItemReply(AsSpan(Hex("50 02")));
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_EQ(out_of_range.error().code, DecodeErrorCode::kTooShort);
  EXPECT_EQ(DecodeLogTocItemReply(AsSpan(Hex("50 02 0500 07 706D00 00"))).error().code,
            DecodeErrorCode::kInvalidField);  // empty name
  EXPECT_EQ(DecodeLogTocItemReply(AsSpan(Hex("50 02 0500 07 706D00 7600 41"))).error().code,
            DecodeErrorCode::kTooLong);  // a byte after the name's NUL
}

TEST(LogToc, ItemReplyEncoderPreconditions) {
  EXPECT_THROW(EncodeLogTocItemReply(LogTocItem{1, static_cast<LogVariableType>(9), "g", "n"}), std::invalid_argument);
  EXPECT_THROW(EncodeLogTocItemReply(LogTocItem{1, LogVariableType::kFloat, "g", ""}), std::invalid_argument);
  EXPECT_THROW(EncodeLogTocItemReply(LogTocItem{1, LogVariableType::kFloat, std::string("a\0b", 3), "n"}),
               std::invalid_argument);
  // 6 + 12 + 13 = 31 payload bytes.
  EXPECT_THROW(EncodeLogTocItemReply(LogTocItem{1, LogVariableType::kFloat, "abcdefghijkl", "abcdefghijklm"}),
               std::invalid_argument);
  EXPECT_NO_THROW(EncodeLogTocItemReply(LogTocItem{1, LogVariableType::kFloat, "abcdefghijkl", "abcdefghijkl"}));
}

TEST(LogControl, CreateBlockVector) {
  const LogCreateBlock block{1, {{LogVariableType::kFloat, 0x0010}, {LogVariableType::kUint16, 0x0203}}};
  EXPECT_EQ(EncodeLogCreateBlock(block), Hex(kCreateHex));
  const DecodeResult<LogCreateBlock> decoded = DecodeLogCreateBlock(AsSpan(Hex(kCreateHex)));
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  EXPECT_EQ(decoded.value().block_id, 1);
  ASSERT_EQ(decoded.value().variables.size(), 2u);
  EXPECT_EQ(decoded.value().variables[0].type, LogVariableType::kFloat);
  EXPECT_EQ(decoded.value().variables[0].variable_id, 0x0010);
  EXPECT_EQ(decoded.value().variables[1].type, LogVariableType::kUint16);
  EXPECT_EQ(decoded.value().variables[1].variable_id, 0x0203);
  // cflib's type byte fetch_as | stored_as << 4: the firmware keeps the low nibble, so does the decoder.
  const DecodeResult<LogCreateBlock> with_storage = DecodeLogCreateBlock(AsSpan(Hex("5D 06 01 77 1000")));
  ASSERT_TRUE(with_storage.ok());
  EXPECT_EQ(with_storage.value().variables[0].type, LogVariableType::kFloat);
}

TEST(LogControl, CreateBlockFillsOnePacket) {
  LogCreateBlock block{2, {}};
  for (uint16_t id = 0; id < 9; ++id) block.variables.push_back({LogVariableType::kUint16, id});  // 18 bytes
  const std::vector<uint8_t> bytes = EncodeLogCreateBlock(block);
  EXPECT_EQ(bytes.size(), 1u + 2 + 27);
  const DecodeResult<LogCreateBlock> decoded = DecodeLogCreateBlock(AsSpan(bytes));
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded.value().variables.size(), 9u);
  EXPECT_EQ(decoded.value().variables[8].variable_id, 8);
}

TEST(LogControl, CreateBlockEncoderPreconditions) {
  EXPECT_THROW(EncodeLogCreateBlock(LogCreateBlock{1, {}}), std::invalid_argument);
  LogCreateBlock ten{1, {}};
  for (uint16_t id = 0; id < 10; ++id) ten.variables.push_back({LogVariableType::kUint8, id});
  EXPECT_THROW(EncodeLogCreateBlock(ten), std::invalid_argument);
  LogCreateBlock too_big{1, {}};
  for (uint16_t id = 0; id < 7; ++id) too_big.variables.push_back({LogVariableType::kFloat, id});  // 28 bytes
  EXPECT_THROW(EncodeLogCreateBlock(too_big), std::invalid_argument);
  EXPECT_THROW(EncodeLogCreateBlock(LogCreateBlock{1, {{static_cast<LogVariableType>(0), 1}}}), std::invalid_argument);
  EXPECT_THROW(EncodeLogCreateBlock(LogCreateBlock{1, {{LogVariableType::kFloat, 0xFFFF}}}), std::invalid_argument);
}

TEST(LogControl, CreateBlockRefusals) {
  // Cut inside a variable entry → refused; cut at an entry boundary is a shorter valid block, never the same.
  const std::vector<uint8_t> valid = Hex(kCreateHex);
  for (size_t size = 0; size < valid.size(); ++size) {
    const auto result = DecodePrefix(kDecodeCreate, valid, size);
    if (result.ok()) {
      EXPECT_LT(result.value().variables.size(), 2u) << size;
    }
  }
  for (size_t size : {0, 1, 2, 3, 4, 5, 7, 8}) EXPECT_FALSE(DecodePrefix(kDecodeCreate, valid, size).ok()) << size;
  ExpectOtherHeadersRefused(kDecodeCreate, valid);
  std::vector<uint8_t> oversize = valid;
  oversize.resize(32, 0x01);
  EXPECT_EQ(kDecodeCreate(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
  ExpectByteRefused(kDecodeCreate, valid, 1, 0x00, DecodeErrorCode::kWrongType);  // v1 create block
  ExpectByteRefused(kDecodeCreate, valid, 3, 0x09, DecodeErrorCode::kInvalidField);
  EXPECT_EQ(DecodeLogCreateBlock(AsSpan(Hex("5D 06 01 07 FFFF"))).error().code, DecodeErrorCode::kInvalidField);
  // 7 floats = 28 value bytes: the firmware answers E2BIG; the decoder refuses.
  EXPECT_EQ(DecodeLogCreateBlock(AsSpan(Hex("5D 06 01 070000 070100 070200 070300 070400 070500 070600"))).error().code,
            DecodeErrorCode::kInvalidField);
}

TEST(LogControl, StartBlock) {
  EXPECT_EQ(EncodeLogStartBlock(LogStartBlock{1, 100}), Hex("5D 03 01 0A"));
  EXPECT_EQ(EncodeLogStartBlock(LogStartBlock{7, 2550}), Hex("5D 03 07 FF"));
  EXPECT_EQ(EncodeLogStartBlock(LogStartBlock{7, 0}), Hex("5D 03 07 00"));
  EXPECT_THROW(EncodeLogStartBlock(LogStartBlock{1, 15}), std::invalid_argument);
  EXPECT_THROW(EncodeLogStartBlock(LogStartBlock{1, 2560}), std::invalid_argument);
  const DecodeResult<LogStartBlock> start = DecodeLogStartBlock(AsSpan(Hex("5D 03 01 0A")));
  ASSERT_TRUE(start.ok());
  EXPECT_EQ(start.value().block_id, 1);
  EXPECT_EQ(start.value().period_ms, 100u);
  ExpectFixedLayoutRefusals(kDecodeStart, Hex("5D 03 01 0A"));
  ExpectByteRefused(kDecodeStart, Hex("5D 03 01 0A"), 1, 0x04, DecodeErrorCode::kWrongType);
}

TEST(LogControl, StopDeleteReset) {
  EXPECT_EQ(EncodeLogBlockCommand(LogBlockCommand{LogControlCommand::kStopBlock, 1}), Hex("5D 04 01"));
  EXPECT_EQ(EncodeLogBlockCommand(LogBlockCommand{LogControlCommand::kDeleteBlock, 1}), Hex("5D 02 01"));
  EXPECT_THROW(EncodeLogBlockCommand(LogBlockCommand{LogControlCommand::kReset, 1}), std::invalid_argument);
  EXPECT_EQ(EncodeLogReset(), Hex("5D 05"));
  ASSERT_TRUE(kDecodeStop(AsSpan(Hex("5D 04 01"))).ok());
  EXPECT_EQ(kDecodeStop(AsSpan(Hex("5D 04 01"))).value().block_id, 1);
  EXPECT_EQ(kDecodeDelete(AsSpan(Hex("5D 02 09"))).value().block_id, 9);
  EXPECT_EQ(kDecodeStop(AsSpan(Hex("5D 02 01"))).error().code, DecodeErrorCode::kWrongType);
  EXPECT_TRUE(kDecodeReset(AsSpan(Hex("5D 05"))).ok());
  ExpectFixedLayoutRefusals(kDecodeStop, Hex("5D 04 01"));
  ExpectFixedLayoutRefusals(kDecodeDelete, Hex("5D 02 01"));
  ExpectFixedLayoutRefusals(kDecodeReset, Hex("5D 05"));
  ExpectByteRefused(kDecodeReset, Hex("5D 05"), 1, 0x06, DecodeErrorCode::kWrongType);
}

TEST(LogControl, Reply) {
  const DecodeResult<LogControlReply> ok = DecodeLogControlReply(AsSpan(Hex("51 06 01 00")));
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.value().command, LogControlCommand::kCreateBlockV2);
  EXPECT_EQ(ok.value().block_id, 1);
  EXPECT_EQ(ok.value().status, kLogStatusOk);
  const DecodeResult<LogControlReply> exists = DecodeLogControlReply(AsSpan(Hex("51 06 01 11")));
  ASSERT_TRUE(exists.ok());
  EXPECT_EQ(exists.value().status, kLogStatusExists);
  EXPECT_EQ(EncodeLogControlReply(LogControlReply{LogControlCommand::kStartBlock, 3, kLogStatusNoEntry}),
            Hex("5D 03 03 02"));
  EXPECT_THROW(EncodeLogControlReply(LogControlReply{static_cast<LogControlCommand>(1), 3, 0}), std::invalid_argument);
  ExpectFixedLayoutRefusals(kDecodeReply, Hex("51 06 01 00"));
  ExpectByteRefused(kDecodeReply, Hex("51 06 01 00"), 1, 0x07, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodeReply, Hex("51 06 01 00"), 1, 0x01, DecodeErrorCode::kWrongType);
}

TEST(LogData, Vector) {
  // Block 1 at 0x123456 ms: float 1.0, uint16 0x0203.
  const std::vector<uint8_t> bytes = Hex("52 01 563412 0000803F 0302");
  const DecodeResult<LogData> data = DecodeLogData(AsSpan(bytes));
  ASSERT_TRUE(data.ok());
  EXPECT_EQ(data.value().block_id, 1);
  EXPECT_EQ(data.value().timestamp_ms, 0x123456u);
  EXPECT_EQ(data.value().values, Hex("0000803F 0302"));
  EXPECT_EQ(EncodeLogData(data.value()), Hex("5E 01 563412 0000803F 0302"));
  EXPECT_THROW(EncodeLogData(LogData{1, 0x1000000, {}}), std::invalid_argument);
  EXPECT_THROW(EncodeLogData(LogData{1, 0, std::vector<uint8_t>(27, 0)}), std::invalid_argument);
}

TEST(LogData, Refusals) {
  // The header part is fixed: every cut below 5 bytes is refused; the value bytes are checked against the block
  // layout by DecodeLogValues (log_value_decoder_test.cc).
  const std::vector<uint8_t> header_only = Hex("52 01 563412");
  ExpectEveryTruncationRefused(kDecodeData, header_only);
  ExpectOtherHeadersRefused(kDecodeData, header_only);
  std::vector<uint8_t> oversize = header_only;
  oversize.resize(32, 0);
  EXPECT_EQ(kDecodeData(AsSpan(oversize)).error().code, DecodeErrorCode::kOversize);
}

}  // namespace
}  // namespace skyshield::crtp
