#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "loop/loop_messages.h"

// The samples of a recording as DDS-free values (one alternative per topic), for the tools that work on
// recordings and live samples alike (`skyshield replay`, `skyshield top`). recording_codec.h converts them
// from and to a recording's CDR bytes.

namespace skyshield::cli {

/// Topic `health`: loop::HealthReport carries no stamp, the tools need it (latency).
struct HealthSample {
  loop::HealthReport report;
  int64_t stamp_ns = 0;
};

using LoopSample = std::variant<loop::StateSample, loop::GoalSample, loop::ProposalSample, loop::BoundsSample,
                                loop::CommandSample, loop::WorldSample, loop::TruthSample, HealthSample>;

/// A sample with the time the recorder (or the monitor) received it, ns of CLOCK_REALTIME.
struct TimedSample {
  LoopSample sample;
  int64_t receive_time_ns = 0;
};

/// One recording's samples that decoded and passed validation, in receive order, and what was dropped.
struct LoadedRecording {
  std::vector<TimedSample> samples;
  uint64_t undecodable = 0;      ///< bytes that are not a sample of their topic
  uint64_t rejected = 0;         ///< decoded samples that failed validation (loop::Check*) or of another drone
  uint64_t corrupt_records = 0;  ///< records that failed their CRC or did not parse (skipped by the reader)
  std::string end = "clean";     ///< clean | truncated | unreadable (common/recording RecordingEnd)
  std::string drone_id;          ///< the header's
  std::string mode;              ///< the header's: restrictive | learned | unspecified
  uint64_t seed = 0;             ///< the header's simulation seed
};
/// The topic a sample travels on (the names of common/dds/qos_profiles.h: "state", "goal", "action_proposal",
/// "disturbance_bounds", "command", "world", "truth", "health").
const char* TopicOf(const LoopSample& sample);
/// The drone the sample is about (its key; for health the drone of the reporting service).
const std::string& DroneOf(const LoopSample& sample);
/// The publisher's stamp_ns; 0 for `world`, which has none.
int64_t StampOf(const LoopSample& sample);

}  // namespace skyshield::cli
