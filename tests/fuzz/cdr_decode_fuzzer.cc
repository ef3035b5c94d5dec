// libFuzzer target: a topic's CDR bytes as a recording holds them → the generated PubSubType's deserialize
// (dds::DecodeRecordedSample) → the services' validation (loop::Check*). The first input byte picks the topic
// (cdr_fuzz_topics.h), the rest is the payload. Neither step may crash or throw: a decode failure is an
// std::nullopt, a bad sample a reason string.

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>

#include "cdr_fuzz_topics.h"
#include "dds/recording_codec.h"
#include "loop/loop_validation.h"

namespace {

using namespace skyshield;

/// Runs the Check* of the sample's topic, once for the drone the sample names (so that the checks get past the
/// drone id) and once for another drone.
void CheckLoopSample(const loop::LoopSample& sample) {
  const dynamics::Input u_lower(0.0, -0.5, -0.5);
  const dynamics::Input u_upper(0.6, 0.5, 0.5);
  for (const std::string& drone : {loop::DroneOf(sample), std::string("cf1")}) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, loop::StateSample>) {
            (void)loop::CheckState(s, drone);
          } else if constexpr (std::is_same_v<T, loop::GoalSample>) {
            (void)loop::CheckGoal(s, drone);
          } else if constexpr (std::is_same_v<T, loop::ProposalSample>) {
            (void)loop::CheckProposal(s, drone);
          } else if constexpr (std::is_same_v<T, loop::BoundsSample>) {
            (void)loop::CheckBounds(s, drone);
          } else if constexpr (std::is_same_v<T, loop::CommandSample>) {
            (void)loop::CheckCommand(s, drone, u_lower, u_upper);
          } else if constexpr (std::is_same_v<T, loop::WorldSample>) {
            (void)loop::CheckWorld(s, drone);
          } else if constexpr (std::is_same_v<T, loop::TruthSample>) {
            (void)loop::CheckTruth(s, drone);
          } else {
            // health has no Check*: the tools only read its fields.
            (void)loop::StampOf(sample);
          }
        },
        sample);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  recording::proto::RecordedSample recorded;
  recorded.set_topic(fuzz::CdrFuzzTopic(data[0]));
  recorded.set_type_name(dds::TypeNameOfTopic(recorded.topic()));
  recorded.set_cdr(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::string error;
  const std::optional<loop::LoopSample> sample = dds::DecodeRecordedSample(recorded, &error);
  if (sample) CheckLoopSample(*sample);
  return 0;
}
