// in_process_link.h documents the contract and the sources relied on.

#include "radio/in_process_link.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::radio {
namespace {

/// SplitMix64 (Steele, Lea & Flood 2014): a distinct, well-mixed seed per direction from one user seed.
uint64_t DirectionSeed(uint64_t seed, uint64_t direction) {
  uint64_t z = seed + (direction + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
constexpr uint64_t kHostToCopter = 0;
constexpr uint64_t kCopterToHost = 1;

bool IsProbability(double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; }

}  // namespace

void ValidateLinkFaults(const LinkFaults& faults) {
  if (!IsProbability(faults.loss)) {
    throw std::invalid_argument("LinkFaults: loss must be in [0, 1], got " + std::to_string(faults.loss));
  }
  if (!IsProbability(faults.reorder)) {
    throw std::invalid_argument("LinkFaults: reorder must be in [0, 1], got " + std::to_string(faults.reorder));
  }
  if (faults.delay.count() < 0) {
    throw std::invalid_argument("LinkFaults: delay must be >= 0 us, got " + std::to_string(faults.delay.count()));
  }
  if (faults.jitter.count() < 0) {
    throw std::invalid_argument("LinkFaults: jitter must be >= 0 us, got " + std::to_string(faults.jitter.count()));
  }
}

// ---- FaultyChannel ----

FaultyChannel::FaultyChannel(const LinkFaults& faults, uint64_t seed, size_t capacity)
    : faults_((ValidateLinkFaults(faults), faults)), capacity_(capacity), random_(seed) {
  if (capacity == 0) throw std::invalid_argument("FaultyChannel: capacity must be at least 1, got 0");
}

double FaultyChannel::Uniform() { return static_cast<double>(random_() >> 11) * 0x1.0p-53; }

FaultyChannel::PushOutcome FaultyChannel::Push(Packet packet) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return PushOutcome::kClosed;
    // Three draws per packet, always, so that the decisions depend only on the seed and the packet count.
    const double loss_draw = Uniform();
    const double jitter_draw = Uniform();
    const double reorder_draw = Uniform();
    if (loss_draw < faults_.loss) {
      ++lost_;
      return PushOutcome::kLost;
    }
    if (pending_.size() >= capacity_) {
      ++full_;
      return PushOutcome::kFull;
    }
    const auto jitter = std::chrono::microseconds(
        static_cast<int64_t>(std::floor(jitter_draw * static_cast<double>(faults_.jitter.count() + 1))));
    const Clock::time_point due = Clock::now() + faults_.delay + jitter;
    const Key key{due, next_order_++};
    pending_.emplace(key, std::move(packet));

    if (held_) {
      // This packet is the successor the held one waited for: deliver the held one right after it.
      auto held = pending_.find(*held_);
      if (held != pending_.end()) {
        Packet held_packet = std::move(held->second);
        pending_.erase(held);
        pending_.emplace(Key{std::max(due, held_due_), next_order_++}, std::move(held_packet));
      }
      held_.reset();
    } else if (reorder_draw < faults_.reorder) {
      // Hold this one back: re-key it to its hold-back deadline; a successor will move it just behind itself.
      Packet held_packet = std::move(pending_.at(key));
      pending_.erase(key);
      const Key held_key{due + kMaxHoldBack, key.second};
      pending_.emplace(held_key, std::move(held_packet));
      held_ = held_key;
      held_due_ = due;
      ++held_back_;
    }
  }
  changed_.notify_all();
  return PushOutcome::kQueued;
}

std::optional<Packet> FaultyChannel::Pop(std::chrono::microseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    if (closed_) return std::nullopt;
    const Clock::time_point now = Clock::now();
    if (!pending_.empty() && pending_.begin()->first.first <= now) {
      auto first = pending_.begin();
      if (held_ && first->first == *held_) held_.reset();  // delivered at its hold-back deadline
      Packet packet = std::move(first->second);
      pending_.erase(first);
      return packet;
    }
    if (now >= deadline) return std::nullopt;
    const Clock::time_point wake = pending_.empty() ? deadline : std::min(deadline, pending_.begin()->first.first);
    changed_.wait_until(lock, wake);
  }
}

void FaultyChannel::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

uint64_t FaultyChannel::lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

uint64_t FaultyChannel::held_back() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return held_back_;
}

uint64_t FaultyChannel::full() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return full_;
}

// ---- InProcessLinkPair ----

namespace {

struct SharedChannels {
  SharedChannels(const LinkFaults& faults, uint64_t seed, size_t capacity)
      : to_copter(faults, DirectionSeed(seed, kHostToCopter), capacity),
        to_host(faults, DirectionSeed(seed, kCopterToHost), capacity) {}
  FaultyChannel to_copter;
  FaultyChannel to_host;
  std::atomic<bool> host_closed{false};
};

class InProcessHost : public CrtpLink {
 public:
  explicit InProcessHost(std::shared_ptr<SharedChannels> channels) : channels_(std::move(channels)) {}
  ~InProcessHost() override { Close(); }

  bool Send(const Packet& packet) override {
    if (channels_->host_closed.load() || !IsWellFormedPacket(packet)) return false;
    switch (channels_->to_copter.Push(packet)) {
      case FaultyChannel::PushOutcome::kQueued:
      case FaultyChannel::PushOutcome::kLost:
        ++packets_sent_;
        return true;
      case FaultyChannel::PushOutcome::kFull:
        ++send_failures_;
        return false;
      case FaultyChannel::PushOutcome::kClosed:
        return false;
    }
    return false;
  }

  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override {
    std::optional<Packet> packet = channels_->to_host.Pop(timeout);
    if (packet) ++packets_received_;
    return packet;
  }

  LinkStatistics statistics() const override {
    LinkStatistics statistics;
    statistics.packets_sent = packets_sent_.load();
    statistics.packets_received = packets_received_.load();
    statistics.send_failures = send_failures_.load();
    statistics.dropped_received = channels_->to_host.full();
    return statistics;
  }

  bool connected() const override { return !channels_->host_closed.load(); }
  std::string uri() const override { return "inprocess:"; }

  void Close() override {
    channels_->host_closed = true;
    channels_->to_copter.Close();
    channels_->to_host.Close();
  }

 private:
  std::shared_ptr<SharedChannels> channels_;
  std::atomic<uint64_t> packets_sent_{0};
  std::atomic<uint64_t> packets_received_{0};
  std::atomic<uint64_t> send_failures_{0};
};

class InProcessCopter : public CopterPort {
 public:
  explicit InProcessCopter(std::shared_ptr<SharedChannels> channels) : channels_(std::move(channels)) {}

  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override {
    return channels_->to_copter.Pop(timeout);
  }

  bool Send(const Packet& packet) override {
    if (!IsWellFormedPacket(packet)) return false;
    const FaultyChannel::PushOutcome outcome = channels_->to_host.Push(packet);
    return outcome == FaultyChannel::PushOutcome::kQueued || outcome == FaultyChannel::PushOutcome::kLost;
  }

 private:
  std::shared_ptr<SharedChannels> channels_;
};

}  // namespace

InProcessLink InProcessLinkPair(const LinkFaults& faults, uint64_t seed, size_t capacity) {
  auto channels = std::make_shared<SharedChannels>(faults, seed, capacity);
  InProcessLink pair;
  pair.host = std::make_unique<InProcessHost>(channels);
  pair.copter = std::make_unique<InProcessCopter>(channels);
  return pair;
}

// ---- FaultyLink ----

namespace {
/// How long the pump threads wait before looking at their stop flag again.
constexpr std::chrono::milliseconds kPumpPeriod{10};

std::unique_ptr<CrtpLink> CheckedLink(std::unique_ptr<CrtpLink> link) {
  if (!link) throw std::invalid_argument("FaultyLink: the wrapped link is null");
  return link;
}
}  // namespace

FaultyLink::FaultyLink(std::unique_ptr<CrtpLink> link, const LinkFaults& faults, uint64_t seed, size_t capacity)
    : link_(CheckedLink(std::move(link))),
      outgoing_(faults, DirectionSeed(seed, kHostToCopter), capacity),
      incoming_(faults, DirectionSeed(seed, kCopterToHost), capacity) {
  sender_ = std::thread([this] {
    while (!stop_.load()) {
      if (std::optional<Packet> packet = outgoing_.Pop(kPumpPeriod)) link_->Send(*packet);
    }
  });
  receiver_ = std::thread([this] {
    while (!stop_.load()) {
      if (std::optional<Packet> packet = link_->Receive(kPumpPeriod)) incoming_.Push(std::move(*packet));
    }
  });
}

FaultyLink::~FaultyLink() { Close(); }

bool FaultyLink::Send(const Packet& packet) {
  if (stop_.load() || !link_->connected() || !IsWellFormedPacket(packet)) return false;
  const FaultyChannel::PushOutcome outcome = outgoing_.Push(packet);
  return outcome == FaultyChannel::PushOutcome::kQueued || outcome == FaultyChannel::PushOutcome::kLost;
}

std::optional<Packet> FaultyLink::Receive(std::chrono::milliseconds timeout) {
  std::optional<Packet> packet = incoming_.Pop(timeout);
  if (packet) ++packets_received_;
  return packet;
}

LinkStatistics FaultyLink::statistics() const {
  LinkStatistics statistics = link_->statistics();
  statistics.packets_received = packets_received_.load();
  statistics.dropped_received += incoming_.full();
  return statistics;
}

bool FaultyLink::connected() const { return !stop_.load() && link_->connected(); }

std::string FaultyLink::uri() const { return link_->uri(); }

void FaultyLink::Close() {
  std::lock_guard<std::mutex> lock(close_mutex_);
  stop_ = true;
  outgoing_.Close();
  incoming_.Close();
  if (sender_.joinable()) sender_.join();
  if (receiver_.joinable()) receiver_.join();
  link_->Close();
}

}  // namespace skyshield::radio
