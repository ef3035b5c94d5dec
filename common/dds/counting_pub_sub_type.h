#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace skyshield::dds {

/// A generated PubSubType that counts payloads it could not deserialize (truncated, garbage or of another
/// layout under the same type name): Fast DDS drops those before any listener sees them, so this is the only
/// place they can be counted for `health`.
template <typename PubSubType>
class CountingPubSubType : public PubSubType {
 public:
  explicit CountingPubSubType(std::shared_ptr<std::atomic<uint64_t>> failures) : failures_(std::move(failures)) {}
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) failures_->fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

 private:
  std::shared_ptr<std::atomic<uint64_t>> failures_;
};

}  // namespace skyshield::dds
