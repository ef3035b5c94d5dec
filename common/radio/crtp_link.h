#pragma once

// The host's end of a CRTP link to a Crazyflie, behind one interface: the Crazyradio over USB
// (`radio://N/CH/RATE/ADDRESS`), one CRTP packet per UDP datagram (`udp://HOST:PORT`, the firmware's
// software-in-the-loop build or the project's simulated copter), and an in-process pair for tests.
// DDS-free: the drone gateway's Crazyflie backend is its user.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyshield::radio {

/// One CRTP packet as it travels: the header byte, then 0..30 payload bytes (crtp::EncodePacket).
using Packet = std::vector<uint8_t>;

/// What a link counted since it was opened (the gateway's health shows it).
struct LinkStatistics {
  uint64_t packets_sent = 0;       ///< packets the host handed to the link and the link sent
  uint64_t packets_received = 0;   ///< packets from the copter handed to the host
  uint64_t null_polls = 0;         ///< null packets the link sent on its own to poll for replies (radio)
  uint64_t retries = 0;            ///< radio retransmissions reported by the Crazyradio (ack byte bits 4-7)
  uint64_t send_failures = 0;      ///< packets never acknowledged after the retries (radio) or not sent (UDP)
  uint64_t dropped_received = 0;   ///< packets from the copter dropped because the host's queue was full
  uint64_t malformed = 0;          ///< bytes from the device that were no CRTP packet (counted, never decoded)
  /// Share (0..1) of the last up to 100 transmissions acknowledged at the first attempt (radio); 1 for links
  /// without acknowledgements.
  double link_quality = 1.0;
};

/// A link that cannot be opened or used, naming its URI: "radio://0/80/2M/E7E7E7E7E7: no Crazyradio (USB
/// 1915:7777) found". The gateway maps it to exit 2 at start.
class LinkError : public std::runtime_error {
 public:
  LinkError(const std::string& uri, const std::string& problem) : std::runtime_error(uri + ": " + problem), uri_(uri) {}
  const std::string& uri() const { return uri_; }

 private:
  std::string uri_;
};

/// The host's end. Thread-safe: Send and Receive may be called from different threads.
class CrtpLink {
 public:
  virtual ~CrtpLink() = default;
  /// Queues one packet for the copter (header + at most 30 bytes). False if the link is down (closed, device
  /// unplugged, socket error) or the packet is malformed (empty, longer than 31 bytes); nothing is sent then.
  virtual bool Send(const Packet& packet) = 0;
  /// The next packet from the copter, waiting at most `timeout`; nullopt if none came (or the link is down).
  virtual std::optional<Packet> Receive(std::chrono::milliseconds timeout) = 0;
  virtual LinkStatistics statistics() const = 0;
  /// False once the link failed for good (USB device gone, socket closed): the gateway's fail-safe takes over.
  virtual bool connected() const = 0;
  /// The URI it was opened with, normalised.
  virtual std::string uri() const = 0;
  /// Stops any worker thread and releases the device; idempotent. Send fails afterwards.
  virtual void Close() = 0;
};

/// Opens `uri`: `radio://N/CH/RATE/ADDRESS` (N index or serial of the Crazyradio, CH 0..125, RATE 250K/1M/2M,
/// ADDRESS 10 hex digits, optional) or `udp://HOST:PORT`.
/// @throws LinkError naming the URI: malformed, device absent or busy, socket cannot be opened.
std::unique_ptr<CrtpLink> OpenLink(const std::string& uri);

}  // namespace skyshield::radio
