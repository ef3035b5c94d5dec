#pragma once

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "mission_core.h"
#include "util/event_loop.h"

namespace skyshield::mission_service {

/// Publishes `world` (durable) and `goal` (durable, one per step) from MissionCore; reads `state`.
class MissionNode {
 public:
  MissionNode(const dds::Participant::Options& participant, MissionConfig config);
  int Run();
  void Stop() { loop_.Stop(); }

 private:
  void PublishHealth();

  util::EventLoop loop_;
  MissionCore core_;
  std::string drone_id_;
  uint64_t goals_ = 0;
  dds::Participant participant_;
  dds::TypedWriter<msg::WorldPubSubType> world_writer_;
  dds::TypedWriter<msg::GoalPubSubType> goal_writer_;
  dds::HealthPublisher health_;
  dds::TypedReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::mission_service
