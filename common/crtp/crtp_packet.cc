#include "crtp/crtp_packet.h"

#include <stdexcept>
#include <string>

namespace skyshield::crtp {

const char* DecodeErrorCodeName(DecodeErrorCode code) {
  switch (code) {
    case DecodeErrorCode::kTooShort: return "too short";
    case DecodeErrorCode::kTooLong: return "too long";
    case DecodeErrorCode::kOversize: return "oversize";
    case DecodeErrorCode::kWrongPort: return "wrong port";
    case DecodeErrorCode::kWrongChannel: return "wrong channel";
    case DecodeErrorCode::kWrongType: return "wrong type";
    case DecodeErrorCode::kInvalidField: return "invalid field";
  }
  return "unknown";
}

uint8_t EncodeHeader(uint8_t port, uint8_t channel) {
  if (port > 0x0F) throw std::invalid_argument("CRTP port must be 0..15, got " + std::to_string(port));
  if (channel > 0x03) throw std::invalid_argument("CRTP channel must be 0..3, got " + std::to_string(channel));
  return static_cast<uint8_t>(port << 4 | kHostLinkBits | channel);
}

std::vector<uint8_t> EncodePacket(uint8_t port, uint8_t channel, const uint8_t* payload, size_t payload_size) {
  if (payload_size > kMaxPayloadSize) {
    throw std::invalid_argument("CRTP payload must be at most 30 bytes, got " + std::to_string(payload_size));
  }
  if (payload == nullptr && payload_size != 0) throw std::invalid_argument("CRTP payload is null with a size");
  std::vector<uint8_t> bytes;
  bytes.reserve(1 + payload_size);
  bytes.push_back(EncodeHeader(port, channel));
  bytes.insert(bytes.end(), payload, payload + payload_size);
  return bytes;
}

std::vector<uint8_t> EncodePacket(uint8_t port, uint8_t channel, const std::vector<uint8_t>& payload) {
  return EncodePacket(port, channel, payload.data(), payload.size());
}

std::vector<uint8_t> EncodePacket(Port port, uint8_t channel, const std::vector<uint8_t>& payload) {
  return EncodePacket(static_cast<uint8_t>(port), channel, payload);
}

std::vector<uint8_t> EncodeNullPacket() { return {kNullPacketHeader}; }

DecodeResult<CrtpFrame> DecodeFrame(ByteSpan bytes) {
  if (bytes.size == 0 || bytes.data == nullptr) {
    return DecodeError{DecodeErrorCode::kTooShort, "CRTP packet: no header byte"};
  }
  if (bytes.size - 1 > kMaxPayloadSize) {
    return DecodeError{DecodeErrorCode::kOversize,
                       "CRTP packet: payload of " + std::to_string(bytes.size - 1) + " bytes, at most 30 allowed"};
  }
  const uint8_t header = bytes.data[0] & kHeaderMask;
  CrtpFrame frame;
  frame.port = static_cast<uint8_t>(header >> 4);
  frame.channel = static_cast<uint8_t>(header & 0x03);
  frame.payload = bytes.Sub(1, bytes.size - 1);
  return frame;
}

bool IsNullPacket(ByteSpan bytes) {
  return bytes.size > 0 && bytes.data != nullptr && (bytes.data[0] & kHeaderMask) == (kNullPacketHeader & kHeaderMask);
}

DecodeResult<ByteSpan> DecodePayload(ByteSpan bytes, Port port, uint8_t channel, const char* what) {
  const DecodeResult<CrtpFrame> frame = DecodeFrame(bytes);
  if (!frame.ok()) return DecodeError{frame.error().code, std::string(what) + ": " + frame.error().message};
  const uint8_t expected_port = static_cast<uint8_t>(port);
  if (frame.value().port != expected_port) {
    return DecodeError{DecodeErrorCode::kWrongPort, std::string(what) + ": port " +
                                                        std::to_string(frame.value().port) + ", expected " +
                                                        std::to_string(expected_port)};
  }
  if (frame.value().channel != channel) {
    return DecodeError{DecodeErrorCode::kWrongChannel, std::string(what) + ": channel " +
                                                           std::to_string(frame.value().channel) + ", expected " +
                                                           std::to_string(channel)};
  }
  return frame.value().payload;
}

bool CheckPayloadSize(ByteSpan payload, size_t expected_size, const char* what, DecodeError* error) {
  if (payload.size == expected_size) return true;
  error->code = payload.size < expected_size ? DecodeErrorCode::kTooShort : DecodeErrorCode::kTooLong;
  error->message = std::string(what) + ": payload of " + std::to_string(payload.size) + " bytes, expected " +
                   std::to_string(expected_size);
  return false;
}

bool CheckPayloadMinimum(ByteSpan payload, size_t minimum_size, const char* what, DecodeError* error) {
  if (payload.size >= minimum_size) return true;
  error->code = DecodeErrorCode::kTooShort;
  error->message = std::string(what) + ": payload of " + std::to_string(payload.size) + " bytes, expected at least " +
                   std::to_string(minimum_size);
  return false;
}

bool CheckTypeByte(ByteSpan payload, uint8_t type, const char* what, DecodeError* error) {
  if (!CheckPayloadMinimum(payload, 1, what, error)) return false;
  if (payload.data[0] == type) return true;
  error->code = DecodeErrorCode::kWrongType;
  error->message = std::string(what) + ": type byte " + std::to_string(payload.data[0]) + ", expected " +
                   std::to_string(type);
  return false;
}

}  // namespace skyshield::crtp
