#pragma once

// Helpers of the CRTP codec tests: hex vectors and the refusal sweeps every decoder goes through.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp::testing {

/// "3C 00 00 80 3F" → {0x3C, 0x00, 0x00, 0x80, 0x3F} (spaces ignored).
inline std::vector<uint8_t> Hex(const std::string& text) {
  std::vector<uint8_t> bytes;
  std::string digits;
  for (char c : text) {
    if (c == ' ') continue;
    digits.push_back(c);
    if (digits.size() == 2) {
      bytes.push_back(static_cast<uint8_t>(std::strtoul(digits.c_str(), nullptr, 16)));
      digits.clear();
    }
  }
  EXPECT_TRUE(digits.empty()) << "odd number of hex digits in '" << text << "'";
  return bytes;
}

/// Decodes a copy of bytes[0, size) held in a heap block of exactly that size, so that a read past the end is
/// a heap overflow under the sanitizers.
template <typename Decoder>
auto DecodePrefix(const Decoder& decode, const std::vector<uint8_t>& bytes, size_t size) {
  std::unique_ptr<uint8_t[]> copy(new uint8_t[size == 0 ? 1 : size]);
  for (size_t i = 0; i < size; ++i) copy[i] = bytes[i];
  return decode(ByteSpan{size == 0 ? nullptr : copy.get(), size});
}

/// Every proper prefix (sizes 0..n-1) of a valid packet is refused.
template <typename Decoder>
void ExpectEveryTruncationRefused(const Decoder& decode, const std::vector<uint8_t>& valid) {
  ASSERT_TRUE(DecodePrefix(decode, valid, valid.size()).ok()) << "the packet itself must decode";
  for (size_t size = 0; size < valid.size(); ++size) {
    EXPECT_FALSE(DecodePrefix(decode, valid, size).ok()) << "prefix of " << size << " bytes was accepted";
  }
}

/// One byte more than the layout is kTooLong; more than 30 payload bytes is kOversize.
template <typename Decoder>
void ExpectLongerRefused(const Decoder& decode, const std::vector<uint8_t>& valid) {
  std::vector<uint8_t> longer = valid;
  longer.push_back(0x00);
  if (longer.size() <= 1 + kMaxPayloadSize) {
    const auto result = decode(AsSpan(longer));
    ASSERT_FALSE(result.ok()) << "one extra byte was accepted";
    EXPECT_EQ(result.error().code, DecodeErrorCode::kTooLong) << result.error().message;
  }
  std::vector<uint8_t> oversize = valid;
  oversize.resize(1 + kMaxPayloadSize + 1, 0x00);
  const auto result = decode(AsSpan(oversize));
  ASSERT_FALSE(result.ok()) << "a 31-byte payload was accepted";
  EXPECT_EQ(result.error().code, DecodeErrorCode::kOversize) << result.error().message;
}

/// Every other port and every other channel in the header is refused with kWrongPort / kWrongChannel; the
/// link bits do not matter (the copter's replies have them clear).
template <typename Decoder>
void ExpectOtherHeadersRefused(const Decoder& decode, const std::vector<uint8_t>& valid) {
  const uint8_t header = valid[0];
  for (int port = 0; port < 16; ++port) {
    if (port == header >> 4) continue;
    std::vector<uint8_t> bytes = valid;
    bytes[0] = static_cast<uint8_t>(port << 4 | (header & 0x0F));
    const auto result = decode(AsSpan(bytes));
    ASSERT_FALSE(result.ok()) << "port " << port << " was accepted";
    EXPECT_EQ(result.error().code, DecodeErrorCode::kWrongPort) << result.error().message;
  }
  for (int channel = 0; channel < 4; ++channel) {
    if (channel == (header & 0x03)) continue;
    std::vector<uint8_t> bytes = valid;
    bytes[0] = static_cast<uint8_t>((header & 0xFC) | channel);
    const auto result = decode(AsSpan(bytes));
    ASSERT_FALSE(result.ok()) << "channel " << channel << " was accepted";
    EXPECT_EQ(result.error().code, DecodeErrorCode::kWrongChannel) << result.error().message;
  }
  for (uint8_t link_bits : {0x00, 0x04, 0x08, 0x0C}) {
    std::vector<uint8_t> bytes = valid;
    bytes[0] = static_cast<uint8_t>((header & 0xF3) | link_bits);
    EXPECT_TRUE(decode(AsSpan(bytes)).ok()) << "link bits " << int{link_bits} << " were refused";
  }
}

/// Byte `index` set to `value` is refused with `code`.
template <typename Decoder>
void ExpectByteRefused(const Decoder& decode, const std::vector<uint8_t>& valid, size_t index, uint8_t value,
                       DecodeErrorCode code) {
  std::vector<uint8_t> bytes = valid;
  bytes.at(index) = value;
  const auto result = decode(AsSpan(bytes));
  ASSERT_FALSE(result.ok()) << "byte " << index << " = " << int{value} << " was accepted";
  EXPECT_EQ(result.error().code, code) << result.error().message;
}

/// The whole sweep for a fixed-layout packet: truncations, one byte more, oversize, other headers.
template <typename Decoder>
void ExpectFixedLayoutRefusals(const Decoder& decode, const std::vector<uint8_t>& valid) {
  ExpectEveryTruncationRefused(decode, valid);
  ExpectLongerRefused(decode, valid);
  ExpectOtherHeadersRefused(decode, valid);
}

}  // namespace skyshield::crtp::testing
