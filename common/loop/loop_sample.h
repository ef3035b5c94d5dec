#pragma once

#include <cstdint>
#include <string>
#include <variant>

#include "loop/loop_messages.h"

// A sample of any loop topic as one DDS-free value (one alternative per topic, DESIGN §2), with the time it
// was received: what a recording holds and what a live monitor sees, for the code that works on both (the
// experiment's measures in common/metrics, `skyshield replay`, `skyshield top`). common/dds/recording_codec.h
// converts them from and to a recording's CDR bytes.

namespace skyshield::loop {

/// Topic `health`: HealthReport carries no stamp, the tools need it (latency).
struct HealthSample {
  HealthReport report;
  int64_t stamp_ns = 0;
};

using LoopSample = std::variant<StateSample, GoalSample, ProposalSample, BoundsSample,
                                CommandSample, WorldSample, TruthSample, HealthSample, MocapPoseSample>;

/// A sample with the time the recorder (or the monitor) received it, ns of CLOCK_REALTIME.
struct TimedSample {
  LoopSample sample;
  int64_t receive_time_ns = 0;
};

/// The topic a sample travels on (the names of common/dds/qos_profiles.h: "state", "goal", "action_proposal",
/// "disturbance_bounds", "command", "world", "truth", "health", "mocap_pose").
const char* TopicOf(const LoopSample& sample);
/// The drone the sample is about (its key; for health the drone of the reporting service).
const std::string& DroneOf(const LoopSample& sample);
/// The publisher's stamp_ns; 0 for `world`, which has none.
int64_t StampOf(const LoopSample& sample);

}  // namespace skyshield::loop
