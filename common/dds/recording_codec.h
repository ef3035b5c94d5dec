#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "config/scenario.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "loop/loop_sample.h"
#include "metrics/loaded_recording.h"
#include "recording/proto/recording.pb.h"

// The recording codec (topics: DESIGN §2): between a recording's samples (common/recording: topic, type name,
// opaque CDR bytes) and the DDS-free loop samples (loop/loop_sample.h). The bytes are what the generated
// PubSubType serializes, decoded with the same PubSubType and common/dds/codec.h. This is the only place where a
// recording meets the IDL types; LoadValidatedRecording is the one loader of the tools that compute measures.

namespace skyshield::dds {

/// The CDR bytes (encapsulation header included) of `message` as its generated PubSubType writes them on
/// the wire.
/// @throws std::runtime_error if the PubSubType refuses to serialize it.
template <typename PubSubType>
std::string SerializeCdr(const typename PubSubType::type& message) {
  static PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) {
    throw std::runtime_error(std::string("cannot serialize a ") + type.getName() + " sample");
  }
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

/// Deserializes CDR bytes with the generated PubSubType. False (never an exception) for bytes that do not
/// deserialize: too short, a bad encapsulation, a bad boolean, an impossible sequence length.
template <typename PubSubType>
bool DeserializeCdr(const std::string& cdr, typename PubSubType::type* message) {
  static PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
  if (!cdr.empty()) std::copy(cdr.begin(), cdr.end(), reinterpret_cast<char*>(payload.data));
  payload.length = static_cast<uint32_t>(cdr.size());
  try {
    return type.deserialize(&payload, message);
  } catch (...) {
    return false;
  }
}

/// The registered type name of a topic's type ("skyshield::msg::State" for "state"), empty for a name that
/// is not one of the nine topics.
std::string TypeNameOfTopic(const std::string& topic);

/// A recorded sample of a received message (the recorder's path: no loop conversion).
/// @throws std::runtime_error as SerializeCdr.
template <typename PubSubType>
recording::proto::RecordedSample RecordMessage(const std::string& topic, const typename PubSubType::type& message,
                                               int64_t receive_time_ns);

/// A loop sample as the recorder would have stored it: dds::Encode, then the PubSubType's CDR. For `health`
/// the sample's stamp_ns is kept (dds::Encode stamps with the current time).
/// @throws std::runtime_error as SerializeCdr.
recording::proto::RecordedSample EncodeRecordedSample(const loop::LoopSample& sample, int64_t receive_time_ns);

/// The loop sample in a recorded sample, or std::nullopt with `error` set (never throws): an unknown topic,
/// a type name that is not the topic's, or CDR bytes that do not deserialize. Decoding never validates:
/// pass the result through loop::Check* (the services' cores do) before trusting it.
std::optional<loop::LoopSample> DecodeRecordedSample(const recording::proto::RecordedSample& sample, std::string* error);

/// Reads a recording of a flight of `scenario` for the tools that compute measures from it (`skyshield fly
/// --stack dds`, `report`, `experiment`): every sample decoded (DecodeRecordedSample) and validated as the
/// services validate it (loop::Check*, the drone the header names, the scenario's input box; states also through
/// a loop::SequenceGate, exact repeats kept); what fails is counted, not used.
/// @throws std::runtime_error if the file cannot be read as a recording.
metrics::LoadedRecording LoadValidatedRecording(const std::string& path, const config::Scenario& scenario);

}  // namespace skyshield::dds
