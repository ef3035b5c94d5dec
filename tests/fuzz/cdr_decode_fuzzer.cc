// libFuzzer target: a topic's CDR bytes as a recording holds them → the generated PubSubType's deserialize
// (dds::DecodeRecordedSample) → the services' validation (loop::Check*). The first input byte picks the topic
// (cdr_fuzz_topics.h), the rest is the payload. Neither step may crash or throw: a decode failure is an
// std::nullopt, a bad sample a reason string.

#include <cstddef>
#include <cstdint>
#include <string>

#include "cdr_fuzz_topics.h"
#include "dds/recording_codec.h"
#include "loop_sample_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield;
  if (size < 1) return 0;
  recording::proto::RecordedSample recorded;
  recorded.set_topic(fuzz::CdrFuzzTopic(data[0]));
  recorded.set_type_name(dds::TypeNameOfTopic(recorded.topic()));
  recorded.set_cdr(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::string error;
  const std::optional<loop::LoopSample> sample = dds::DecodeRecordedSample(recorded, &error);
  if (sample) {
    // Once for the drone the sample names (so that the checks get past the drone id), once for another.
    (void)fuzz::CheckLoopSample(*sample, loop::DroneOf(*sample));
    (void)fuzz::CheckLoopSample(*sample, "cf1");
    (void)loop::StampOf(*sample);
  }
  return 0;
}
