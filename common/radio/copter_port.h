#pragma once

// The copter's end of a CRTP link: what a simulated Crazyflie (common/crtp_sim) receives from the host and sends
// back. Implemented by the UDP listener (`udp://HOST:PORT` seen from the copter) and by the copter end of the
// in-process pair (radio::InProcessLinkPair).

#include <chrono>
#include <optional>

#include "radio/crtp_link.h"

namespace skyshield::radio {

class CopterPort {
 public:
  virtual ~CopterPort() = default;
  /// The next packet from the host, waiting at most `timeout`; nullopt if none came.
  virtual std::optional<Packet> Receive(std::chrono::milliseconds timeout) = 0;
  /// Sends one packet to the host (header + at most 30 bytes). False if it cannot (no host known yet on UDP,
  /// port closed, malformed packet).
  virtual bool Send(const Packet& packet) = 0;
};

}  // namespace skyshield::radio
