#pragma once

// Checks that an experiment's run directory is complete and its files are what they claim to be: PNGs decode,
// SVGs and index.html parse as XML, every local link of the page resolves, summary.json has the documented keys.
// And synthetic run directories to check: recordings of synthetic flights in the recorder's format.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "loop/loop_sample.h"
#include "recording/proto/recording.pb.h"

namespace skyshield::testing {

/// Decodes a PNG with cairo (libpng); returns its size, or {0, 0} with a gtest failure.
std::pair<int, int> DecodePng(const std::string& path);
/// Parses a file as XML with libxml2 (no recovery, no network); returns the root element's name, or "" with a
/// gtest failure (the parser's first error in the message).
std::string ParseXmlRoot(const std::string& path);
/// The relative targets of every img src and a href of an XHTML file.
std::vector<std::string> LocalLinks(const std::string& path);
/// Every check on a run directory written by WriteExperimentReport; returns summary.json.
nlohmann::json CheckRunDirectory(const std::string& run_dir);

/// Writes `samples` as a recording of drone cf1 with `mode` and `seed` in its header (the recorder's format).
void WriteSyntheticRecording(const std::string& path, const std::vector<loop::TimedSample>& samples, config::ShieldMode mode,
                             uint64_t seed = 1);
/// The same with the header given whole (scenario text, start time, timing: what a recorder writes).
void WriteSyntheticRecording(const std::string& path, const std::vector<loop::TimedSample>& samples,
                             recording::proto::RecordingHeader header);
/// A run directory <TempDir>/<name> with one synthetic flight per mode (seed 1): restrictive never safe, learned
/// safe every other step. Returns its path.
std::string MakeSyntheticRunDirectory(const std::string& name);
/// The same with one flight of each mode listed (restrictive: never safe; the others the learned flight's
/// verdicts, every second step safe).
std::string MakeSyntheticRunDirectory(const std::string& name, const std::vector<config::ShieldMode>& modes);

}  // namespace skyshield::testing
