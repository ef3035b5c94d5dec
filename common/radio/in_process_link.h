#pragma once

// Links for tests: an in-process host/copter pair sharing two bounded queues, and the same fault injection
// (loss, delay, jitter, reordering) as a wrapper around any CrtpLink, e.g. a UdpLink, so that the gateway can be
// tested over real sockets with a bad channel.
//
// Fault model, applied independently to each direction, one decision per packet in the order packets are sent:
//  - lost with probability `loss` (a lost packet still counts as sent: the sender cannot tell, as on a radio);
//  - otherwise due at send time + delay + U(0, jitter), and delivered in order of due time (jitter can reorder);
//  - with probability `reorder` a packet is held back behind the next delivered one: it is delivered right after
//    that one (never earlier than its own due time). A held packet with no successor within kMaxHoldBack of its
//    due time is delivered then. While one packet is held, the next one is not held.
// The decisions come from a 64-bit Mersenne Twister seeded from `seed` (a different stream per direction), with
// three draws per packet (loss, jitter, reorder) whatever the probabilities are, so a seed gives the same
// decisions for the same sequence of packets on every platform. Only the timing of delivery depends on the clock.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <utility>

#include "radio/copter_port.h"
#include "radio/crtp_link.h"
#include "radio/packet_queue.h"

namespace skyshield::radio {

struct LinkFaults {
  double loss = 0.0;                   ///< probability (0..1) that a packet is lost, each direction
  std::chrono::microseconds delay{0};  ///< added to every packet, >= 0
  std::chrono::microseconds jitter{0}; ///< uniform extra delay in [0, jitter], >= 0
  double reorder = 0.0;                ///< probability (0..1) that a packet is held back behind the next one
};

/// How long a held-back packet waits for a successor before it is delivered anyway.
inline constexpr std::chrono::milliseconds kMaxHoldBack{50};

/// @throws std::invalid_argument if loss or reorder is not in [0, 1] (or not finite), delay or jitter negative.
void ValidateLinkFaults(const LinkFaults& faults);

/// One direction of a faulty channel: a bounded queue of packets that become available at their due time.
/// Thread-safe.
class FaultyChannel {
 public:
  using Clock = std::chrono::steady_clock;
  enum class PushOutcome { kQueued, kLost, kFull, kClosed };

  /// @throws std::invalid_argument for bad faults (ValidateLinkFaults) or capacity 0.
  FaultyChannel(const LinkFaults& faults, uint64_t seed, size_t capacity = kDefaultQueueCapacity);

  /// Applies the faults to `packet`; kFull if `capacity` packets are pending (the packet is dropped).
  PushOutcome Push(Packet packet);
  /// The next due packet, waiting at most `timeout`; nullopt on timeout or once closed.
  std::optional<Packet> Pop(std::chrono::microseconds timeout);
  /// Wakes waiters; pushes are refused and pops return nullopt afterwards.
  void Close();

  uint64_t lost() const;       ///< packets the loss decision dropped
  uint64_t held_back() const;  ///< packets held back behind their successor
  uint64_t full() const;       ///< packets refused because the queue was full

 private:
  using Key = std::pair<Clock::time_point, uint64_t>;  // (due, order)
  double Uniform();  // [0, 1), 53 bits of one draw

  const LinkFaults faults_;
  const size_t capacity_;
  std::mt19937_64 random_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<Key, Packet> pending_;
  std::optional<Key> held_;               // key of the packet held back, while it waits for a successor
  Clock::time_point held_due_{};          // its own due time
  uint64_t next_order_ = 0;
  bool closed_ = false;
  uint64_t lost_ = 0;
  uint64_t held_back_ = 0;
  uint64_t full_ = 0;
};

/// A host end and a copter end connected in the process.
struct InProcessLink {
  std::unique_ptr<CrtpLink> host;
  std::unique_ptr<CopterPort> copter;
};

/// Both ends share two FaultyChannels (host to copter, copter to host) of `capacity` packets each, seeded from
/// `seed`. The host's uri() is "inprocess:". Either end may be destroyed first; closing the host closes both
/// directions. A full queue makes Send return false (the host counts it in send_failures; a packet refused on
/// its way to the host is counted in the host's dropped_received).
/// @throws std::invalid_argument for bad faults or capacity 0.
InProcessLink InProcessLinkPair(const LinkFaults& faults = {}, uint64_t seed = 1,
                                size_t capacity = kDefaultQueueCapacity);

/// Wraps `link` with the faults of LinkFaults on both directions: packets given to Send go through a
/// FaultyChannel and a thread that hands them to `link`; a thread reads `link` and puts what it reads through a
/// second FaultyChannel that Receive reads. statistics() are the wrapped link's, except packets_received (what
/// this wrapper handed out) and dropped_received (the wrapped link's plus this wrapper's full queue). Send
/// returns false if the wrapped link is disconnected, the packet is malformed or the queue is full.
class FaultyLink : public CrtpLink {
 public:
  /// @throws std::invalid_argument if link is null, for bad faults or capacity 0.
  FaultyLink(std::unique_ptr<CrtpLink> link, const LinkFaults& faults, uint64_t seed = 1,
             size_t capacity = kDefaultQueueCapacity);
  ~FaultyLink() override;
  FaultyLink(const FaultyLink&) = delete;
  FaultyLink& operator=(const FaultyLink&) = delete;

  bool Send(const Packet& packet) override;
  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override;
  LinkStatistics statistics() const override;
  bool connected() const override;
  std::string uri() const override;
  void Close() override;

 private:
  std::unique_ptr<CrtpLink> link_;
  FaultyChannel outgoing_;
  FaultyChannel incoming_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> packets_received_{0};
  std::thread sender_;
  std::thread receiver_;
  std::mutex close_mutex_;
};

}  // namespace skyshield::radio
