#pragma once

#include <memory>
#include <string>

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "loop/loop_messages.h"

namespace skyshield::dds {

/// Publishes a service's loop::HealthReport on the `health` topic (BEST_EFFORT), keyed by service and drone, in
/// the service's own partition (security::HealthPartition), to which its permissions restrict it.
class HealthPublisher {
 public:
  /// @throws std::runtime_error if the writer cannot be created.
  HealthPublisher(Participant& participant, std::string service, std::string drone_id);
  /// Stamps, numbers and publishes the report (service and drone_id are filled in). Until MarkReady(), the
  /// status goes out as STARTING whatever the report says: peers (the lockstep gateway) wait for a service's
  /// first non-STARTING report before the first step.
  void Publish(loop::HealthReport report);
  /// The service's endpoints have matched their peers.
  void MarkReady() { ready_ = true; }
  bool ready() const { return ready_; }

 private:
  bool ready_ = false;
  std::string service_;
  std::string drone_id_;
  uint64_t seq_ = 0;
  TypedWriter<msg::HealthPubSubType> writer_;
};

msg::Health Encode(const loop::HealthReport& report);
loop::HealthReport Decode(const msg::Health& message);

}  // namespace skyshield::dds
