#pragma once

// Link service (port 15) and platform service (port 13) packets.
//
// Sources relied on (Bitcraze):
//  - firmware src/modules/src/crtpservice.c: linkEcho 0 (the packet is sent back as received), linkSource 1
//    (the reply is 30 bytes: "Bitcraze Crazyflie" then zeros), linkSink 2 (ignored);
//  - firmware src/modules/interface/crtp.h: the null packet, header & 0xF3 == 0xF3 (port 15, channel 3); see
//    crtp_packet.h EncodeNullPacket;
//  - firmware src/modules/src/platformservice.c: channel versionCommand 1 with getProtocolVersion 0 (reply
//    [0x00] and the int CRTP_PROTOCOL_VERSION written little-endian over 4 bytes: 5 payload bytes) and
//    getFirmwareVersion 1 (reply [0x01] then the version tag V_STAG, without NUL, cut at 29 characters);
//  - cflib/crazyflie/platformservice.py: VERSION_COMMAND 1, VERSION_GET_PROTOCOL 0 (reads data[1] only),
//    VERSION_GET_FIRMWARE 1.

#include <cstdint>
#include <string>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp {

inline constexpr uint8_t kLinkEchoChannel = 0;
inline constexpr uint8_t kLinkSourceChannel = 1;
inline constexpr uint8_t kLinkSinkChannel = 2;
inline constexpr uint8_t kPlatformVersionChannel = 1;
inline constexpr uint8_t kPlatformGetProtocolVersion = 0x00;
inline constexpr uint8_t kPlatformGetFirmwareVersion = 0x01;
/// The text at the start of a link source reply (crtpservice.c).
inline constexpr const char* kLinkSourceText = "Bitcraze Crazyflie";

// ---- Link service (port 15) ----

/// [0xFC][payload]. @throws std::invalid_argument if payload exceeds 30 bytes.
std::vector<uint8_t> EncodeLinkEcho(const std::vector<uint8_t>& payload);
/// Port 15 channel 0, any payload of 0..30 bytes (the echo of a request).
DecodeResult<std::vector<uint8_t>> DecodeLinkEcho(ByteSpan bytes);

/// [0xFD]: asks for one 30-byte source packet.
std::vector<uint8_t> EncodeLinkSourceRequest();
/// Port 15 channel 1, exactly 30 payload bytes; returns them.
DecodeResult<std::vector<uint8_t>> DecodeLinkSourceReply(ByteSpan bytes);

/// [0xFE][payload]: discarded by the copter (bandwidth tests). @throws std::invalid_argument over 30 bytes.
std::vector<uint8_t> EncodeLinkSink(const std::vector<uint8_t>& payload);

// ---- Platform service (port 13), version channel ----

/// [0xDD][0x00].
std::vector<uint8_t> EncodeProtocolVersionRequest();
/// [0xDD][0x00][i32 version] (the copter's reply; for tests and simulation).
std::vector<uint8_t> EncodeProtocolVersionReply(int32_t version);
/// Port 13 channel 1, type 0x00, exactly 5 payload bytes [0x00][i32] (the firmware writes an int; cflib reads
/// only its low byte). A version outside 0..255 is kInvalidField.
DecodeResult<uint8_t> DecodeProtocolVersionReply(ByteSpan bytes);

/// [0xDD][0x01].
std::vector<uint8_t> EncodeFirmwareVersionRequest();
/// [0xDD][0x01][tag, cut at 29 characters] (the copter's reply; for tests and simulation).
/// @throws std::invalid_argument if the tag contains NUL.
std::vector<uint8_t> EncodeFirmwareVersionReply(const std::string& tag);
/// Port 13 channel 1, type 0x01; the tag is the bytes after the type, up to the first NUL if any.
DecodeResult<std::string> DecodeFirmwareVersionReply(ByteSpan bytes);

}  // namespace skyshield::crtp
