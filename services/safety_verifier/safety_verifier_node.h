#pragma once

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/service_node.h"
#include "dds/typed_endpoints.h"
#include "safety_verifier_core.h"

namespace skyshield::safety_verifier {

/// Wires DDS samples to SafetyVerifierCore on a dds::ServiceNode: every sample goes to the core, then the core
/// is asked for a command; the loop also wakes at the core's deadline (the wait for proposal(k) and bounds(k)).
/// Publishes `command` and, every second, `health`. Only this service writes `command`.
/// `state`, `action_proposal`, `disturbance_bounds` and `world` each have one writer in the loop (the gateway, the
/// policy, the predictor, the mission): their readers keep to the first writer heard until it is silent for 1 s
/// (dds::OneWriterReader), and count what other writers send (health `foreign_*`).
class SafetyVerifierNode {
 public:
  /// @throws std::runtime_error if DDS entities cannot be created; std::invalid_argument for a bad config.
  SafetyVerifierNode(const dds::Participant::Options& participant, SafetyVerifierConfig config);
  /// Runs until Stop(). Returns 0.
  int Run();
  /// Thread-safe.
  void Stop() { node_.Stop(); }

 private:
  void TryDecide();
  loop::HealthReport HealthReport() const;

  dds::ServiceNode node_;  // first: the endpoints below use its participant
  SafetyVerifierCore core_;
  dds::TypedWriter<msg::CommandPubSubType> command_writer_;
  dds::OneWriterReader<msg::WorldPubSubType> world_reader_;
  dds::SourcedPostingReader<msg::GoalPubSubType> goal_reader_;
  dds::OneWriterReader<msg::ActionProposalPubSubType> proposal_reader_;
  dds::OneWriterReader<msg::DisturbanceBoundsPubSubType> bounds_reader_;
  dds::OneWriterReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::safety_verifier
