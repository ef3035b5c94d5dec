#include "crtp/link_packets.h"

#include <cstring>
#include <stdexcept>

#include "crtp/little_endian.h"

namespace skyshield::crtp {
namespace {

constexpr size_t kTagRoom = kMaxPayloadSize - 1;

}  // namespace

std::vector<uint8_t> EncodeLinkEcho(const std::vector<uint8_t>& payload) {
  return EncodePacket(Port::kLink, kLinkEchoChannel, payload);
}

DecodeResult<std::vector<uint8_t>> DecodeLinkEcho(ByteSpan bytes) {
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLink, kLinkEchoChannel, "link echo");
  if (!payload.ok()) return payload.error();
  return std::vector<uint8_t>(payload.value().data, payload.value().data + payload.value().size);
}

std::vector<uint8_t> EncodeLinkSourceRequest() {
  return EncodePacket(Port::kLink, kLinkSourceChannel, std::vector<uint8_t>{});
}

DecodeResult<std::vector<uint8_t>> DecodeLinkSourceReply(ByteSpan bytes) {
  constexpr const char* kWhat = "link source reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLink, kLinkSourceChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckPayloadSize(payload.value(), kMaxPayloadSize, kWhat, &error)) return error;
  return std::vector<uint8_t>(payload.value().data, payload.value().data + payload.value().size);
}

std::vector<uint8_t> EncodeLinkSink(const std::vector<uint8_t>& payload) {
  return EncodePacket(Port::kLink, kLinkSinkChannel, payload);
}

std::vector<uint8_t> EncodeProtocolVersionRequest() {
  return EncodePacket(Port::kPlatform, kPlatformVersionChannel, std::vector<uint8_t>{kPlatformGetProtocolVersion});
}

std::vector<uint8_t> EncodeProtocolVersionReply(int32_t version) {
  std::vector<uint8_t> payload{kPlatformGetProtocolVersion};
  AppendU32Le(payload, static_cast<uint32_t>(version));
  return EncodePacket(Port::kPlatform, kPlatformVersionChannel, payload);
}

DecodeResult<uint8_t> DecodeProtocolVersionReply(ByteSpan bytes) {
  constexpr const char* kWhat = "protocol version reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kPlatform, kPlatformVersionChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kPlatformGetProtocolVersion, kWhat, &error)) return error;
  if (!CheckPayloadSize(p, 5, kWhat, &error)) return error;
  const auto version = static_cast<int32_t>(LoadU32Le(p.data + 1));
  if (version < 0 || version > 255) {
    return DecodeError{DecodeErrorCode::kInvalidField, std::string(kWhat) + ": version " + std::to_string(version)};
  }
  return static_cast<uint8_t>(version);
}

std::vector<uint8_t> EncodeFirmwareVersionRequest() {
  return EncodePacket(Port::kPlatform, kPlatformVersionChannel, std::vector<uint8_t>{kPlatformGetFirmwareVersion});
}

std::vector<uint8_t> EncodeFirmwareVersionReply(const std::string& tag) {
  if (tag.find('\0') != std::string::npos) throw std::invalid_argument("firmware version tag contains NUL");
  const size_t kept = tag.size() < kTagRoom ? tag.size() : kTagRoom;  // platformservice.c cuts at 29
  std::vector<uint8_t> payload;
  payload.reserve(1 + kept);
  AppendU8(payload, kPlatformGetFirmwareVersion);
  for (size_t i = 0; i < kept; ++i) AppendU8(payload, static_cast<uint8_t>(tag[i]));
  return EncodePacket(Port::kPlatform, kPlatformVersionChannel, payload);
}

DecodeResult<std::string> DecodeFirmwareVersionReply(ByteSpan bytes) {
  constexpr const char* kWhat = "firmware version reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kPlatform, kPlatformVersionChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kPlatformGetFirmwareVersion, kWhat, &error)) return error;
  const auto* text = reinterpret_cast<const char*>(p.data + 1);
  const size_t room = p.size - 1;
  const void* nul = room == 0 ? nullptr : std::memchr(text, 0, room);
  const size_t length = nul == nullptr ? room : static_cast<size_t>(static_cast<const char*>(nul) - text);
  return std::string(text, length);
}

}  // namespace skyshield::crtp
