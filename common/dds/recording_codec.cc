#include "dds/recording_codec.h"

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/qos_profiles.h"
#include "loop/loop_validation.h"
#include "recording/recording_reader.h"
#include "recording/recording_format.h"

namespace skyshield::dds {
namespace {

template <typename PubSubType>
std::string NameOf() {
  static const std::string name = PubSubType().getName();
  return name;
}

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

// Deserializes with PubSubType and converts with dds::Decode.
template <typename PubSubType>
std::optional<loop::LoopSample> DecodeAs(const recording::proto::RecordedSample& sample, std::string* error) {
  typename PubSubType::type message;
  if (!DeserializeCdr<PubSubType>(sample.cdr(), &message)) {
    *error = "the CDR bytes of a '" + sample.topic() + "' sample do not deserialize as " + NameOf<PubSubType>();
    return std::nullopt;
  }
  if constexpr (std::is_same_v<PubSubType, msg::HealthPubSubType>) {
    return loop::LoopSample(loop::HealthSample{dds::Decode(message), message.stamp_ns()});
  } else {
    return loop::LoopSample(dds::Decode(message));
  }
}

}  // namespace

std::string TypeNameOfTopic(const std::string& topic) {
  if (topic == dds::kStateTopic) return NameOf<msg::StatePubSubType>();
  if (topic == dds::kGoalTopic) return NameOf<msg::GoalPubSubType>();
  if (topic == dds::kProposalTopic) return NameOf<msg::ActionProposalPubSubType>();
  if (topic == dds::kBoundsTopic) return NameOf<msg::DisturbanceBoundsPubSubType>();
  if (topic == dds::kCommandTopic) return NameOf<msg::CommandPubSubType>();
  if (topic == dds::kWorldTopic) return NameOf<msg::WorldPubSubType>();
  if (topic == dds::kTruthTopic) return NameOf<msg::TruthPubSubType>();
  if (topic == dds::kHealthTopic) return NameOf<msg::HealthPubSubType>();
  if (topic == dds::kMocapPoseTopic) return NameOf<msg::MocapPosePubSubType>();
  return "";
}

template <typename PubSubType>
recording::proto::RecordedSample RecordMessage(const std::string& topic, const typename PubSubType::type& message,
                                               int64_t receive_time_ns) {
  return recording::MakeRecordedSample(topic, NameOf<PubSubType>(), receive_time_ns, SerializeCdr<PubSubType>(message));
}

template recording::proto::RecordedSample RecordMessage<msg::StatePubSubType>(const std::string&, const msg::State&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::GoalPubSubType>(const std::string&, const msg::Goal&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::ActionProposalPubSubType>(const std::string&,
                                                                                       const msg::ActionProposal&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::DisturbanceBoundsPubSubType>(const std::string&,
                                                                                          const msg::DisturbanceBounds&,
                                                                                          int64_t);
template recording::proto::RecordedSample RecordMessage<msg::CommandPubSubType>(const std::string&, const msg::Command&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::WorldPubSubType>(const std::string&, const msg::World&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::TruthPubSubType>(const std::string&, const msg::Truth&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::HealthPubSubType>(const std::string&, const msg::Health&, int64_t);
template recording::proto::RecordedSample RecordMessage<msg::MocapPosePubSubType>(const std::string&, const msg::MocapPose&, int64_t);

recording::proto::RecordedSample EncodeRecordedSample(const loop::LoopSample& sample, int64_t receive_time_ns) {
  return std::visit(
      Overloaded{
          [&](const loop::StateSample& s) { return RecordMessage<msg::StatePubSubType>(dds::kStateTopic, dds::Encode(s), receive_time_ns); },
          [&](const loop::GoalSample& s) { return RecordMessage<msg::GoalPubSubType>(dds::kGoalTopic, dds::Encode(s), receive_time_ns); },
          [&](const loop::ProposalSample& s) {
            return RecordMessage<msg::ActionProposalPubSubType>(dds::kProposalTopic, dds::Encode(s), receive_time_ns);
          },
          [&](const loop::BoundsSample& s) {
            return RecordMessage<msg::DisturbanceBoundsPubSubType>(dds::kBoundsTopic, dds::Encode(s), receive_time_ns);
          },
          [&](const loop::CommandSample& s) {
            return RecordMessage<msg::CommandPubSubType>(dds::kCommandTopic, dds::Encode(s), receive_time_ns);
          },
          [&](const loop::WorldSample& s) { return RecordMessage<msg::WorldPubSubType>(dds::kWorldTopic, dds::Encode(s), receive_time_ns); },
          [&](const loop::TruthSample& s) { return RecordMessage<msg::TruthPubSubType>(dds::kTruthTopic, dds::Encode(s), receive_time_ns); },
          [&](const loop::HealthSample& s) {
            msg::Health m = dds::Encode(s.report);
            m.stamp_ns(s.stamp_ns);
            return RecordMessage<msg::HealthPubSubType>(dds::kHealthTopic, m, receive_time_ns);
          },
          [&](const loop::MocapPoseSample& s) {
            return RecordMessage<msg::MocapPosePubSubType>(dds::kMocapPoseTopic, dds::Encode(s), receive_time_ns);
          }},
      sample);
}

std::optional<loop::LoopSample> DecodeRecordedSample(const recording::proto::RecordedSample& sample, std::string* error) {
  const std::string& topic = sample.topic();
  const std::string expected = TypeNameOfTopic(topic);
  if (expected.empty()) {
    *error = "unknown topic '" + topic + "'";
    return std::nullopt;
  }
  if (sample.type_name() != expected) {
    *error = "type '" + sample.type_name() + "' on topic '" + topic + "', expected '" + expected + "'";
    return std::nullopt;
  }
  if (topic == dds::kStateTopic) return DecodeAs<msg::StatePubSubType>(sample, error);
  if (topic == dds::kGoalTopic) return DecodeAs<msg::GoalPubSubType>(sample, error);
  if (topic == dds::kProposalTopic) return DecodeAs<msg::ActionProposalPubSubType>(sample, error);
  if (topic == dds::kBoundsTopic) return DecodeAs<msg::DisturbanceBoundsPubSubType>(sample, error);
  if (topic == dds::kCommandTopic) return DecodeAs<msg::CommandPubSubType>(sample, error);
  if (topic == dds::kWorldTopic) return DecodeAs<msg::WorldPubSubType>(sample, error);
  if (topic == dds::kTruthTopic) return DecodeAs<msg::TruthPubSubType>(sample, error);
  if (topic == dds::kMocapPoseTopic) return DecodeAs<msg::MocapPosePubSubType>(sample, error);
  return DecodeAs<msg::HealthPubSubType>(sample, error);
}

namespace {

std::optional<std::string> Check(const loop::LoopSample& sample, const std::string& drone, const config::Scenario& scenario) {
  return std::visit(
      [&](const auto& s) -> std::optional<std::string> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, loop::StateSample>) return loop::CheckState(s, drone);
        if constexpr (std::is_same_v<T, loop::GoalSample>) return loop::CheckGoal(s, drone);
        if constexpr (std::is_same_v<T, loop::ProposalSample>) return loop::CheckProposal(s, drone);
        if constexpr (std::is_same_v<T, loop::BoundsSample>) return loop::CheckBounds(s, drone);
        if constexpr (std::is_same_v<T, loop::CommandSample>) {
          return loop::CheckCommand(s, drone, scenario.quadrotor.InputLower(), scenario.quadrotor.InputUpper());
        }
        if constexpr (std::is_same_v<T, loop::WorldSample>) return loop::CheckWorld(s, drone);
        if constexpr (std::is_same_v<T, loop::TruthSample>) return loop::CheckTruth(s, drone);
        if constexpr (std::is_same_v<T, loop::MocapPoseSample>) return loop::CheckMocapPose(s, drone);
        return std::nullopt;  // health: counters and text, not used for measures
      },
      sample);
}

}  // namespace

metrics::LoadedRecording LoadValidatedRecording(const std::string& path, const config::Scenario& scenario) {
  const recording::RecordingContents contents = recording::ReadRecording(path);
  metrics::LoadedRecording loaded;
  loaded.corrupt_records = contents.corrupt_records;
  loaded.end = contents.end == recording::RecordingEnd::kTruncated    ? "truncated"
               : contents.end == recording::RecordingEnd::kUnreadable ? "unreadable"
                                                                       : "clean";
  loaded.drone_id = contents.header.drone_id();
  loaded.mode = config::ParseShieldMode(recording::ShieldModeName(contents.header.mode()));  // none if unspecified
  loaded.seed = contents.header.seed();
  // The states pass the services' own sequence gate too: a state with a seq far ahead or behind the gateway's
  // stream, or whose time does not advance with it (another participant's, a flood), is not this flight's. An
  // exact repeat (a re-delivery) is kept as before.
  loop::SequenceGate state_gate;
  for (const auto& recorded : contents.samples) {
    std::string error;
    auto sample = DecodeRecordedSample(recorded, &error);
    if (!sample) {
      ++loaded.undecodable;
      continue;
    }
    // The header names the run's drone; samples of any other drone on the domain are not this flight's.
    if (Check(*sample, loaded.drone_id, scenario)) {
      ++loaded.rejected;
      continue;
    }
    if (const auto* state = std::get_if<loop::StateSample>(&*sample)) {
      const loop::SequenceGate::Result result = state_gate.Offer(state->seq, state->sim_time_s);
      if (result != loop::SequenceGate::Result::kAccepted && result != loop::SequenceGate::Result::kRepeated) {
        ++loaded.rejected;
        continue;
      }
    }
    loaded.samples.push_back(loop::TimedSample{std::move(*sample), recorded.receive_time_ns()});
  }
  return loaded;
}

}  // namespace skyshield::dds
