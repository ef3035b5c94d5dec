#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "loop/loop_sample.h"

// One recording of a flight as the measures see it: the samples that decoded and passed the services'
// validation, and what was dropped. common/dds/recording_codec.h (LoadValidatedRecording) fills it; the
// report (common/report) and `skyshield fly --stack dds` compute their measures from it.

namespace skyshield::metrics {

/// One recording's samples that decoded and passed validation, in receive order, and what was dropped.
struct LoadedRecording {
  std::vector<loop::TimedSample> samples;
  uint64_t undecodable = 0;      ///< bytes that are not a sample of their topic
  uint64_t rejected = 0;         ///< decoded samples that failed validation (loop::Check*) or of another drone
  uint64_t corrupt_records = 0;  ///< records that failed their CRC or did not parse (skipped by the reader)
  std::string end = "clean";     ///< clean | truncated | unreadable (common/recording RecordingEnd)
  std::string drone_id;          ///< the header's
  std::optional<config::ShieldMode> mode;  ///< the header's; empty if it names none (SHIELD_MODE_UNSPECIFIED)
  uint64_t seed = 0;             ///< the header's simulation seed
};

/// The header's mode as text: config::ShieldModeName, or "unspecified".
inline const char* RecordedModeName(const std::optional<config::ShieldMode>& mode) {
  return mode ? config::ShieldModeName(*mode) : "unspecified";
}

}  // namespace skyshield::metrics
