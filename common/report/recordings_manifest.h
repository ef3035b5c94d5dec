#pragma once

#include <string>
#include <vector>

#include "recording/proto/recording.pb.h"
#include "report/experiment_manifest.h"

// A run directory made from recordings that were not flown by `skyshield experiment` (`skyshield record` beside
// `skyshield up`, `fly --stack dds --record`, the recorder of docker-compose): each recording's header carries
// the scenario's full text, the mode, the seed and the timing, which is all the manifest needs.

namespace skyshield::report {

/// One recording of the run: its path relative to the run directory and its header (RecordingReader's).
struct AdoptedRecording {
  std::string relative_path;
  recording::proto::RecordingHeader header;
};

/// The manifest of a run made of `recordings`: one flight per recording, numbered within its mode in the order
/// of the headers' start times; scenario_name, timing and created_utc (the earliest start) from the headers.
/// @throws util::InputError naming the recording when: there are none; a path is empty, absolute or escapes
///         the run directory; one is listed twice; a header has no mode or no scenario text; or the recordings disagree on the
///         scenario's text or on the timing (a report compares flights of one scenario).
ExperimentManifest ManifestFromRecordings(const std::vector<AdoptedRecording>& recordings);

/// Writes <run_dir>/scenario.textproto (the recordings' scenario text) and <run_dir>/manifest.json for
/// `recordings` (paths inside run_dir, relative or absolute), read with RecordingReader.
/// @throws util::InputError if run_dir already holds a manifest.json, a recording lies outside run_dir or
///         cannot be opened as a recording, or as ManifestFromRecordings.
/// @throws std::runtime_error if a file cannot be written.
ExperimentManifest AdoptRecordings(const std::string& run_dir, const std::vector<std::string>& recordings);

}  // namespace skyshield::report
