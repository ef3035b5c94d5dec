#pragma once

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/service_node.h"
#include "dds/typed_endpoints.h"
#include "mission_core.h"

namespace skyshield::mission_service {

/// Publishes `world` (durable) and `goal` (durable, one per step) from MissionCore; reads `state`. On a
/// dds::ServiceNode: each state goes to the core, which answers at once (no deadline).
class MissionNode {
 public:
  MissionNode(const dds::Participant::Options& participant, MissionConfig config);
  int Run();
  void Stop() { node_.Stop(); }

 private:
  void OnState(const loop::StateSample& state);
  loop::HealthReport HealthReport() const;

  dds::ServiceNode node_;  // first: the endpoints below use its participant
  MissionCore core_;
  uint64_t goals_ = 0;
  dds::TypedWriter<msg::WorldPubSubType> world_writer_;
  dds::TypedWriter<msg::GoalPubSubType> goal_writer_;
  dds::OneWriterReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::mission_service
