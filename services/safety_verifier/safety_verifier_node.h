#pragma once

#include <memory>

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "safety_verifier_core.h"
#include "util/event_loop.h"

namespace skyshield::safety_verifier {

/// Wires DDS samples to SafetyVerifierCore: readers post to one event loop, which feeds the core, publishes
/// `command` and, every second, `health`. Only this service writes `command`.
class SafetyVerifierNode {
 public:
  /// @throws std::runtime_error if DDS entities cannot be created; std::invalid_argument for a bad config.
  SafetyVerifierNode(const dds::Participant::Options& participant, SafetyVerifierConfig config);
  /// Runs until Stop(). Returns 0.
  int Run();
  /// Thread-safe.
  void Stop() { loop_.Stop(); }

 private:
  void TryDecide();
  void PublishHealth();

  util::EventLoop loop_;
  SafetyVerifierCore core_;
  dds::Participant participant_;  // before the endpoints: destroyed after them
  dds::TypedWriter<msg::CommandPubSubType> command_writer_;
  dds::HealthPublisher health_;
  dds::TypedReader<msg::WorldPubSubType> world_reader_;
  dds::TypedReader<msg::GoalPubSubType> goal_reader_;
  dds::TypedReader<msg::ActionProposalPubSubType> proposal_reader_;
  dds::TypedReader<msg::DisturbanceBoundsPubSubType> bounds_reader_;
  dds::TypedReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::safety_verifier
