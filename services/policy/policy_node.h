#pragma once

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/service_node.h"
#include "dds/typed_endpoints.h"
#include "policy_core.h"

namespace skyshield::policy {

/// Wires DDS samples to PolicyCore on a dds::ServiceNode: every sample goes to the core, then the core is asked
/// for a proposal; the loop also wakes at the core's deadline (the wait for the goal in force). Publishes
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
  void Stop() { node_.Stop(); }

 private:
  void TryPropose();
  void AfterCommand();
  loop::HealthReport HealthReport() const;

  dds::ServiceNode node_;  // first: the endpoints below use its participant
  PolicyCore core_;
  uint64_t reported_checkpoint_failures_ = 0;
  dds::TypedWriter<msg::ActionProposalPubSubType> proposal_writer_;
  dds::PostingReader<msg::GoalPubSubType> goal_reader_;
  dds::PostingReader<msg::CommandPubSubType> command_reader_;
  dds::OneWriterReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::policy
