#include "crtp/crazyradio_reply.h"

#include <string>

namespace skyshield::crtp {

DecodeResult<RadioReply> DecodeRadioReply(ByteSpan bytes) {
  if (bytes.size == 0 || bytes.data == nullptr) {
    return DecodeError{DecodeErrorCode::kTooShort, "Crazyradio reply: no status byte"};
  }
  if (bytes.size - 1 > kMaxRadioAckPayloadSize) {
    return DecodeError{DecodeErrorCode::kOversize, "Crazyradio reply: ack payload of " +
                                                       std::to_string(bytes.size - 1) + " bytes, at most 32"};
  }
  const uint8_t status = bytes.data[0];
  RadioReply reply;
  reply.ack = (status & 0x01) != 0;
  reply.power_detector = (status & 0x02) != 0;
  reply.retry_count = static_cast<uint8_t>(status >> 4);
  reply.payload.assign(bytes.data + 1, bytes.data + bytes.size);
  return reply;
}

}  // namespace skyshield::crtp
