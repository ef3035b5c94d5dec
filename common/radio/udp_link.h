#pragma once

// CRTP over UDP: one CRTP packet per datagram, both ends.
//
// Wire format, as relied on here (Bitcraze sources, read at crazyflie-lib-python 0417fba):
//  - cflib/crtp/udpdriver.py (rewritten in 99ad0e3, "improve udp driver ...", #592): each datagram is exactly
//    one CRTP packet, [header][payload 0..30 bytes], 1..31 bytes. "No additional framing, checksums, or
//    encapsulation". The driver connect()s a UDP socket to HOST:PORT and sends nothing at connect and nothing
//    at close: no handshake. Its receive thread queues any non-empty datagram as header + data. Its scan probes
//    ports 19850..19859 with the null packet 0xFF and takes any answer as a copter.
//  - The driver before 99ad0e3 was different and is NOT followed here: it sent "\xFF\x01\x01\x01" at connect
//    and "\xFF\x01\x02\x02" at close, and appended a one-byte sum (mod 256) to every datagram it sent.
//  - crazyflie-firmware: the master branch read (2a18fc2) has no UDP or software-in-the-loop link. A stored
//    version of src/hal/src/udplink_sim.c (commit 5d6052f, not on that master branch) does the same as cflib:
//    recvfrom() into the packet's raw bytes (size = bytes - 1; an empty datagram is skipped), the sender of
//    every datagram becomes the peer, sendto() of header + data; no checksum, no handshake. Its
//    src/init/instance_sim.c (stored version c029df3) binds UDP port 50000 unless given --port; cflib's scan looks
//    at 19850..19859 instead, so a URI names the port explicitly.
//
// Here: the host end (UdpLink) connect()s like cflib, so only the copter's datagrams are read. The copter end
// (UdpCopterPort) binds HOST:PORT and answers the sender of the first well-formed datagram it gets; unlike
// the firmware file above, which re-learns the peer from every datagram, datagrams from any other address are
// counted and dropped while that host is heard (a second host would otherwise steer the copter), and a new host
// takes over once the current one has been silent for kHostSilence (a host that reconnected or was restarted,
// as a gateway after `skyshield radio check`). A datagram
// that is empty or longer than 31 bytes is counted as malformed and never queued. Every queue is bounded; a
// packet arriving at a full queue is counted as dropped. Both ends stop and join their receive thread in
// Close() and in the destructor.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "radio/copter_port.h"
#include "radio/crtp_link.h"
#include "radio/link_uri.h"
#include "radio/packet_queue.h"

namespace skyshield::radio {

/// The host's end of `udp://HOST:PORT`.
class UdpLink : public CrtpLink {
 public:
  /// Opens a socket connected to uri.ipv4:uri.port and starts the receive thread.
  /// @throws LinkError naming the URI if the socket cannot be created or connected.
  /// @throws std::invalid_argument if queue_capacity is 0.
  explicit UdpLink(const UdpUri& uri, size_t queue_capacity = kDefaultQueueCapacity);
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  bool Send(const Packet& packet) override;
  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override;
  LinkStatistics statistics() const override;
  bool connected() const override { return connected_.load(); }
  std::string uri() const override { return uri_; }
  void Close() override;

  /// The local (ephemeral) port the socket was given.
  uint16_t local_port() const { return local_port_; }

 private:
  void ReceiveLoop();

  const std::string uri_;
  std::mutex socket_mutex_;  // Send against Close
  int socket_ = -1;
  uint16_t local_port_ = 0;
  PacketQueue received_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{true};
  std::atomic<uint64_t> packets_sent_{0};
  std::atomic<uint64_t> packets_received_{0};
  std::atomic<uint64_t> send_failures_{0};
  std::atomic<uint64_t> dropped_received_{0};
  std::atomic<uint64_t> malformed_{0};
  std::thread receiver_;
};

/// What the copter's end counted.
struct UdpCopterPortStatistics {
  uint64_t packets_received = 0;   ///< packets handed to the copter
  uint64_t packets_sent = 0;       ///< packets sent to the host
  uint64_t send_failures = 0;      ///< Send refused: no host known yet, malformed packet, socket error
  uint64_t dropped_received = 0;   ///< datagrams dropped because the copter's queue was full
  uint64_t malformed = 0;          ///< empty datagrams and datagrams over 31 bytes
  uint64_t from_other_hosts = 0;   ///< datagrams from another address than the current host's, dropped
  uint64_t host_changes = 0;       ///< times a new host took over from a silent one
};

/// The copter's end: listens on HOST:PORT, answers the current host (the first sender, until it falls silent).
class UdpCopterPort : public CopterPort {
 public:
  /// How long the current host must have been silent before another sender becomes the host.
  static constexpr std::chrono::milliseconds kHostSilence{1000};
  /// Binds host:port; port 0 lets the system choose (see bound_port()).
  /// @throws std::invalid_argument if host is not an IPv4 literal or "localhost", or queue_capacity is 0.
  /// @throws LinkError naming "udp://host:port" if the socket cannot be bound (port in use).
  UdpCopterPort(const std::string& host, uint16_t port, size_t queue_capacity = kDefaultQueueCapacity);
  ~UdpCopterPort() override;
  UdpCopterPort(const UdpCopterPort&) = delete;
  UdpCopterPort& operator=(const UdpCopterPort&) = delete;

  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override;
  bool Send(const Packet& packet) override;

  /// The port bound (the chosen one when constructed with port 0).
  uint16_t bound_port() const { return bound_port_; }
  /// True once a datagram came, so answers have a destination.
  bool host_known() const { return host_known_.load(); }
  UdpCopterPortStatistics statistics() const;
  /// Stops the receive thread and closes the socket; idempotent.
  void Close();

 private:
  void ReceiveLoop();

  std::mutex socket_mutex_;  // Send against Close
  int socket_ = -1;
  uint16_t bound_port_ = 0;
  PacketQueue received_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> host_known_{false};
  /// The host's IPv4 address (network order) in the high 32 bits and its port (network order) in the low 16:
  /// one atomic, so that Send never pairs one host's address with another's port.
  std::atomic<uint64_t> host_{0};
  std::chrono::steady_clock::time_point last_from_host_;  // receive thread only
  std::atomic<uint64_t> host_changes_{0};
  std::atomic<uint64_t> packets_received_{0};
  std::atomic<uint64_t> packets_sent_{0};
  std::atomic<uint64_t> send_failures_{0};
  std::atomic<uint64_t> dropped_received_{0};
  std::atomic<uint64_t> malformed_{0};
  std::atomic<uint64_t> from_other_hosts_{0};
  std::thread receiver_;
};

}  // namespace skyshield::radio
