#pragma once

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "policy_core.h"
#include "util/event_loop.h"

namespace skyshield::policy {

/// Wires DDS samples to PolicyCore: readers post to one event loop, which feeds the core, publishes
/// `action_proposal` and, every second, `health`; writes a last checkpoint when stopped.
class PolicyNode {
 public:
  /// @throws std::runtime_error if DDS entities cannot be created; std::invalid_argument for a bad config;
  ///         learning::CheckpointError if the resume checkpoint cannot be used.
  PolicyNode(const dds::Participant::Options& participant, PolicyConfig config);
  /// Runs until Stop(), then writes the final checkpoint (if configured). Returns 0, or 1 if that checkpoint
  /// could not be written.
  int Run();
  /// Thread-safe.
  void Stop() { loop_.Stop(); }

 private:
  void TryPropose();
  void AfterCommand();
  void PublishHealth();

  util::EventLoop loop_;
  PolicyCore core_;
  uint64_t reported_checkpoint_failures_ = 0;
  dds::Participant participant_;  // before the endpoints: destroyed after them
  dds::TypedWriter<msg::ActionProposalPubSubType> proposal_writer_;
  dds::HealthPublisher health_;
  dds::TypedReader<msg::GoalPubSubType> goal_reader_;
  dds::TypedReader<msg::CommandPubSubType> command_reader_;
  dds::TypedReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::policy
