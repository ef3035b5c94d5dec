#pragma once

// The Crazyradio PA's USB reply to one sent packet (bulk endpoint 0x81), as cflib/drivers/crazyradio.py
// (`send_packet`, class `_radio_ack`) reads it:
//   byte 0: bit 0 ack received, bit 1 power detector, bits 4-7 retransmissions used; bytes 1..: the ack
//   payload, i.e. the copter's CRTP packet (header first), empty when the copter had nothing queued.
// cflib treats a status byte of 0 as "no ack" and the rest as meaningless; so does this decoder's caller.
// The nRF24 carries at most 32 payload bytes per ack.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "crtp/decode_result.h"

namespace skyshield::crtp {

/// nRF24LU1 ack payload limit.
inline constexpr size_t kMaxRadioAckPayloadSize = 32;

struct RadioReply {
  bool ack = false;             ///< the copter acknowledged the packet
  bool power_detector = false;  ///< the radio's power detector bit
  uint8_t retry_count = 0;      ///< 0..15 retransmissions before the ack (or before giving up)
  std::vector<uint8_t> payload; ///< the ack payload (a CRTP packet, header first); meaningful only with ack
};

/// Errors: an empty reply (kTooShort), an ack payload over 32 bytes (kOversize).
DecodeResult<RadioReply> DecodeRadioReply(ByteSpan bytes);

}  // namespace skyshield::crtp
