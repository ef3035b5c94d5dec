#pragma once

// CRTP framing: the one-byte header, the payload limit and the null packet. The codec of every packet in
// common/crtp builds on this file.
//
// Sources relied on (Bitcraze, read at crazyflie-firmware 2a18fc2 and crazyflie-lib-python 0417fba):
//  - firmware src/modules/interface/crtp.h: CRTP_HEADER(port, channel), CRTP_MAX_DATA_SIZE 30, the port enum,
//    CRTP_IS_NULL_PACKET ((header & 0xF3) == 0xF3), the header bit fields (channel bits 0-1, link bits 2-3,
//    port bits 4-7);
//  - cflib/crtp/crtpstack.py: the host sets the link bits (`3 << 2`, i.e. 0x0C) in every header it sends.
//
// Wire format: [header][payload 0..30 bytes]; header = port << 4 | 0x0C (host) | channel. The copter's replies
// may carry other link bits, so decoding masks with 0xF3 and reads port = h >> 4, channel = h & 0x03.
//
// Errors (the convention of the whole library):
//  - Encoders (Encode*) take values, validate them and throw std::invalid_argument naming the field and the
//    value when a precondition fails (port > 15, channel > 3, payload > 30 bytes, a non-finite float, an id out
//    of range, too many variables). They return the complete packet, header first.
//  - Decoders (Decode*) take the complete packet's bytes, header first, as a ByteSpan, never throw on bad bytes
//    and never read outside the span: a length, port, channel, type byte or field that does not fit the layout
//    is a DecodeError.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "crtp/decode_result.h"

namespace skyshield::crtp {

/// CRTP payload limit (firmware crtp.h CRTP_MAX_DATA_SIZE).
inline constexpr size_t kMaxPayloadSize = 30;
/// The link bits (2-3) the host sets in every header it sends (cflib crtpstack.py).
inline constexpr uint8_t kHostLinkBits = 0x0C;
/// Decoding mask: keeps port and channel, drops the link bits.
inline constexpr uint8_t kHeaderMask = 0xF3;
/// The null packet: header 0xFF (port 15, channel 3) and no payload; the host sends it to poll for replies.
inline constexpr uint8_t kNullPacketHeader = 0xFF;

/// Ports (firmware crtp.h CRTPPort).
enum class Port : uint8_t {
  kConsole = 0x00,
  kParam = 0x02,
  kSetpoint = 0x03,
  kMem = 0x04,
  kLog = 0x05,
  kLocalization = 0x06,
  kSetpointGeneric = 0x07,
  kSetpointHighLevel = 0x08,
  kSupervisor = 0x09,
  kPlatform = 0x0D,
  kLink = 0x0F,
};

/// A view of `bytes` (valid while the vector lives and is not resized).
inline ByteSpan AsSpan(const std::vector<uint8_t>& bytes) { return ByteSpan{bytes.data(), bytes.size()}; }

/// A decoded frame: the port and channel of the header and a view of the payload inside the decoded bytes.
struct CrtpFrame {
  uint8_t port = 0;     ///< 0..15
  uint8_t channel = 0;  ///< 0..3
  ByteSpan payload;     ///< 0..30 bytes, pointing into the decoded span
};

/// The header byte the host sends: port << 4 | 0x0C | channel.
/// @throws std::invalid_argument if port > 15 or channel > 3.
uint8_t EncodeHeader(uint8_t port, uint8_t channel);

/// [header][payload].
/// @throws std::invalid_argument if port > 15, channel > 3 or payload_size > 30 (or payload is null with a
///         non-zero size).
std::vector<uint8_t> EncodePacket(uint8_t port, uint8_t channel, const uint8_t* payload, size_t payload_size);
std::vector<uint8_t> EncodePacket(uint8_t port, uint8_t channel, const std::vector<uint8_t>& payload);
std::vector<uint8_t> EncodePacket(Port port, uint8_t channel, const std::vector<uint8_t>& payload);

/// The one-byte null packet {0xFF}.
std::vector<uint8_t> EncodeNullPacket();

/// Splits [header][payload]. Errors: an empty span (kTooShort), a payload over 30 bytes (kOversize).
DecodeResult<CrtpFrame> DecodeFrame(ByteSpan bytes);

/// True for a frame whose header masks to 0xF3 (firmware CRTP_IS_NULL_PACKET); false for an empty span.
bool IsNullPacket(ByteSpan bytes);

/// DecodeFrame, then checks port and channel (kWrongPort, kWrongChannel). `what` names the packet in messages.
DecodeResult<ByteSpan> DecodePayload(ByteSpan bytes, Port port, uint8_t channel, const char* what);

/// kTooShort / kTooLong unless payload.size == expected_size; `what` names the packet. Returns true if it fits.
bool CheckPayloadSize(ByteSpan payload, size_t expected_size, const char* what, DecodeError* error);

/// kTooShort if payload.size < minimum_size. Returns true if it fits.
bool CheckPayloadMinimum(ByteSpan payload, size_t minimum_size, const char* what, DecodeError* error);

/// kTooShort for an empty payload, kWrongType unless payload[0] == type. Returns true if it fits.
bool CheckTypeByte(ByteSpan payload, uint8_t type, const char* what, DecodeError* error);

}  // namespace skyshield::crtp
