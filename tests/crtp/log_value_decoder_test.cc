#include "crtp/log_value_decoder.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::DecodePrefix;
using testing::Hex;

const LogBlockLayout& AllTypes() {
  static const LogBlockLayout layout({LogVariableType::kUint8, LogVariableType::kInt8, LogVariableType::kUint16,
                                      LogVariableType::kInt16, LogVariableType::kUint32, LogVariableType::kInt32,
                                      LogVariableType::kFloat, LogVariableType::kFp16});
  return layout;
}

// u8 200, i8 -1, u16 1000, i16 -2, u32 0x01020304, i32 -100000 (0xFFFE7960), float 1.5, FP16 -2.0 (0xC000).
const char* const kAllTypesHex = "C8 FF E803 FEFF 04030201 6079FEFF 0000C03F 00C0";

TEST(LogBlockLayout, SizesAndPreconditions) {
  EXPECT_EQ(AllTypes().value_bytes(), 20u);
  EXPECT_THROW(LogBlockLayout({}), std::invalid_argument);
  EXPECT_THROW(LogBlockLayout({static_cast<LogVariableType>(0)}), std::invalid_argument);
  EXPECT_THROW(LogBlockLayout(std::vector<LogVariableType>(7, LogVariableType::kFloat)), std::invalid_argument);
  EXPECT_EQ(LogBlockLayout(std::vector<LogVariableType>(13, LogVariableType::kInt16)).value_bytes(), 26u);
}

TEST(LogValues, DecodesEveryType) {
  const std::vector<uint8_t> bytes = Hex(kAllTypesHex);
  const DecodeResult<std::vector<double>> values = DecodeLogValues(AllTypes(), AsSpan(bytes));
  ASSERT_TRUE(values.ok()) << values.error().message;
  EXPECT_EQ(values.value(), (std::vector<double>{200, -1, 1000, -2, 16909060, -100000, 1.5, -2.0}));
}

TEST(LogValues, EncodesEveryType) {
  EXPECT_EQ(EncodeLogValues(AllTypes(), {200, -1, 1000, -2, 16909060, -100000, 1.5, -2.0}), Hex(kAllTypesHex));
}

TEST(LogValues, DecodesAFullLogDataPacket) {
  // stateEstimate-style block: three floats x, y, z = 1, 2, 3 at t = 1000 ms.
  const std::vector<uint8_t> packet = Hex("52 03 E80300 0000803F 00000040 00004040");
  const DecodeResult<LogData> data = DecodeLogData(AsSpan(packet));
  ASSERT_TRUE(data.ok());
  EXPECT_EQ(data.value().timestamp_ms, 1000u);
  const LogBlockLayout layout(std::vector<LogVariableType>(3, LogVariableType::kFloat));
  const DecodeResult<std::vector<double>> values = DecodeLogValues(layout, AsSpan(data.value().values));
  ASSERT_TRUE(values.ok());
  EXPECT_EQ(values.value(), (std::vector<double>{1, 2, 3}));
}

TEST(LogValues, RoundTripsRandomValues) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 500; ++i) {
    std::vector<uint8_t> bytes(AllTypes().value_bytes());
    for (uint8_t& b : bytes) b = static_cast<uint8_t>(byte(rng));
    const DecodeResult<std::vector<double>> values = DecodeLogValues(AllTypes(), AsSpan(bytes));
    if (!values.ok()) continue;  // a random float or FP16 pattern that is NaN or infinite
    EXPECT_EQ(EncodeLogValues(AllTypes(), values.value()), bytes);
  }
}

TEST(LogValues, RefusesWrongLength) {
  const std::vector<uint8_t> bytes = Hex(kAllTypesHex);
  const auto decode = [](ByteSpan b) { return DecodeLogValues(AllTypes(), b); };
  for (size_t size = 0; size < bytes.size(); ++size) {
    const auto result = DecodePrefix(decode, bytes, size);
    ASSERT_FALSE(result.ok()) << size;
    EXPECT_EQ(result.error().code, DecodeErrorCode::kTooShort);
  }
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(decode(AsSpan(longer)).error().code, DecodeErrorCode::kTooLong);
}

TEST(LogValues, RefusesNonFinite) {
  const LogBlockLayout floats({LogVariableType::kFloat});
  EXPECT_EQ(DecodeLogValues(floats, AsSpan(Hex("0000C07F"))).error().code, DecodeErrorCode::kInvalidField);
  EXPECT_EQ(DecodeLogValues(floats, AsSpan(Hex("000080FF"))).error().code, DecodeErrorCode::kInvalidField);
  const LogBlockLayout halves({LogVariableType::kFp16});
  EXPECT_EQ(DecodeLogValues(halves, AsSpan(Hex("007C"))).error().code, DecodeErrorCode::kInvalidField);
  EXPECT_EQ(DecodeLogValues(halves, AsSpan(Hex("007E"))).error().code, DecodeErrorCode::kInvalidField);
}

TEST(LogValues, EncoderPreconditions) {
  const LogBlockLayout u8({LogVariableType::kUint8});
  EXPECT_THROW(EncodeLogValues(u8, {}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(u8, {256}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(u8, {-1}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(u8, {1.5}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(u8, {std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  const LogBlockLayout i32({LogVariableType::kInt32});
  EXPECT_EQ(EncodeLogValues(i32, {-2147483648.0}), Hex("00000080"));
  EXPECT_THROW(EncodeLogValues(i32, {2147483648.0}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(LogBlockLayout({LogVariableType::kFloat}), {1e39}), std::invalid_argument);
  EXPECT_THROW(EncodeLogValues(LogBlockLayout({LogVariableType::kFp16}), {70000}), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::crtp
