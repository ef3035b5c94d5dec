#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "dds/health_reader.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"

namespace skyshield::cli {

/// One reader per topic of the system, for the tools that watch everything (`skyshield record`, `top`): the loop
/// topics with the record profile, goal and world with the durable one (TRANSIENT_LOCAL both: the last samples
/// published before the tool joined arrive),
/// mocap_pose with its own BEST_EFFORT profile (a motion-capture bridge's stream; a RELIABLE reader would not match it),
/// health with its own BEST_EFFORT profile (a RELIABLE reader would never match its writers), through
/// dds::HealthReader: a report is taken only from its service's own partition, so no participant ends a recording
/// by speaking for the gateway. Every sample goes to `handler.OnMessage<PubSubType>(topic, message)`, on a Fast DDS
/// thread.
template <typename Handler>
class AllTopicReaders {
 public:
  AllTopicReaders(dds::Participant& p, Handler& h)
      : state_(Make<msg::StatePubSubType>(p, h, dds::kStateTopic, dds::kRecordReaderProfile)),
        goal_(Make<msg::GoalPubSubType>(p, h, dds::kGoalTopic, dds::kRecordDurableReaderProfile)),
        proposal_(Make<msg::ActionProposalPubSubType>(p, h, dds::kProposalTopic, dds::kRecordReaderProfile)),
        bounds_(Make<msg::DisturbanceBoundsPubSubType>(p, h, dds::kBoundsTopic, dds::kRecordReaderProfile)),
        command_(Make<msg::CommandPubSubType>(p, h, dds::kCommandTopic, dds::kRecordReaderProfile)),
        world_(Make<msg::WorldPubSubType>(p, h, dds::kWorldTopic, dds::kRecordDurableReaderProfile)),
        truth_(Make<msg::TruthPubSubType>(p, h, dds::kTruthTopic, dds::kRecordReaderProfile)),
        mocap_pose_(Make<msg::MocapPosePubSubType>(p, h, dds::kMocapPoseTopic, dds::ReaderProfile(dds::kMocapPoseTopic))),
        health_(std::make_unique<dds::HealthReader>(
            p, "monitor", [&h](msg::Health&& m) { h.template OnMessage<msg::HealthPubSubType>(dds::kHealthTopic, m); })) {}

  /// Every topic of the control loop (state, goal, action_proposal, disturbance_bounds, command, truth) has at
  /// least one matched writer.
  bool LoopTopicsMatched() const {
    return state_->matched_writers() >= 1 && goal_->matched_writers() >= 1 && proposal_->matched_writers() >= 1 &&
           bounds_->matched_writers() >= 1 && command_->matched_writers() >= 1 && truth_->matched_writers() >= 1;
  }

  /// Payloads of any topic that failed to deserialize.
  uint64_t malformed() const {
    return state_->malformed() + goal_->malformed() + proposal_->malformed() + bounds_->malformed() +
           command_->malformed() + world_->malformed() + truth_->malformed() + mocap_pose_->malformed() +
           health_->malformed();
  }

  /// Health reports refused as spoken for another service (dds::HealthReader::impostors).
  uint64_t impostor_health() const { return health_->impostors(); }

 private:
  template <typename PubSubType>
  static std::unique_ptr<dds::TypedReader<PubSubType>> Make(dds::Participant& participant, Handler& handler, const char* topic,
                                                            const std::string& profile) {
    return std::make_unique<dds::TypedReader<PubSubType>>(
        participant, topic,
        [&handler, topic](typename PubSubType::type&& m) { handler.template OnMessage<PubSubType>(topic, m); }, profile);
  }

  std::unique_ptr<dds::TypedReader<msg::StatePubSubType>> state_;
  std::unique_ptr<dds::TypedReader<msg::GoalPubSubType>> goal_;
  std::unique_ptr<dds::TypedReader<msg::ActionProposalPubSubType>> proposal_;
  std::unique_ptr<dds::TypedReader<msg::DisturbanceBoundsPubSubType>> bounds_;
  std::unique_ptr<dds::TypedReader<msg::CommandPubSubType>> command_;
  std::unique_ptr<dds::TypedReader<msg::WorldPubSubType>> world_;
  std::unique_ptr<dds::TypedReader<msg::TruthPubSubType>> truth_;
  std::unique_ptr<dds::TypedReader<msg::MocapPosePubSubType>> mocap_pose_;
  std::unique_ptr<dds::HealthReader> health_;
};

}  // namespace skyshield::cli
