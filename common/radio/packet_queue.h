#pragma once

// A bounded, thread-safe FIFO of CRTP packets between a link's worker thread and its user. A full queue refuses
// the packet (the caller counts the drop); Close wakes every waiter and refuses further packets.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include "radio/crtp_link.h"

namespace skyshield::radio {

/// Capacity of the links' queues unless told otherwise.
inline constexpr size_t kDefaultQueueCapacity = 256;

class PacketQueue {
 public:
  /// @throws std::invalid_argument if capacity is 0.
  explicit PacketQueue(size_t capacity = kDefaultQueueCapacity);

  /// False (packet not queued) if the queue is full or closed.
  bool Push(Packet packet);
  /// The oldest packet, waiting at most `timeout`; nullopt on timeout or once closed and empty.
  std::optional<Packet> Pop(std::chrono::microseconds timeout);
  /// The oldest packet if there is one, without waiting.
  std::optional<Packet> TryPop();
  /// Refuses further pushes and wakes the waiters; packets already queued can still be popped.
  void Close();
  size_t size() const;
  size_t capacity() const { return capacity_; }

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_;
  std::deque<Packet> packets_;
  bool closed_ = false;
};

/// True if `packet` has the shape of a CRTP packet: a header and at most 30 payload bytes (1..31 bytes).
bool IsWellFormedPacket(const Packet& packet);

}  // namespace skyshield::radio
