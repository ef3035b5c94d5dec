// packet_queue.h documents the contract and the sources relied on.

#include "radio/packet_queue.h"

#include <stdexcept>
#include <utility>

#include "crtp/crtp_packet.h"

namespace skyshield::radio {

PacketQueue::PacketQueue(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("PacketQueue: capacity must be at least 1, got 0");
}

bool PacketQueue::Push(Packet packet) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_ || packets_.size() >= capacity_) return false;
    packets_.push_back(std::move(packet));
  }
  not_empty_.notify_one();
  return true;
}

std::optional<Packet> PacketQueue::Pop(std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  not_empty_.wait_for(lock, timeout, [this] { return closed_ || !packets_.empty(); });
  if (packets_.empty()) return std::nullopt;
  Packet packet = std::move(packets_.front());
  packets_.pop_front();
  return packet;
}

std::optional<Packet> PacketQueue::TryPop() { return Pop(std::chrono::microseconds(0)); }

void PacketQueue::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  not_empty_.notify_all();
}

size_t PacketQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return packets_.size();
}

bool IsWellFormedPacket(const Packet& packet) {
  return !packet.empty() && packet.size() <= 1 + crtp::kMaxPayloadSize;
}

}  // namespace skyshield::radio
