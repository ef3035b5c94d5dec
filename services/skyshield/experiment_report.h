#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "recording_samples.h"

namespace skyshield::cli {

/// Reads one recording of a flight of `scenario` (validation uses its input box). @throws std::runtime_error if
/// it cannot.
using RecordingLoader = std::function<LoadedRecording(const std::string& path, const config::Scenario& scenario)>;

struct ExperimentReport {
  nlohmann::json summary;          ///< what summary.json holds
  std::vector<std::string> files;  ///< every file written, relative to the run directory
};

/// Computes an experiment's measures and draws its figures from the run directory alone (manifest.json, the
/// scenario copy, the recordings; experiment_manifest.h) and writes summary.json, figures/ and index.html
/// into it. Flights are analysed one at a time (a full canyon flight is ~15,000 steps). A flight whose
/// recording cannot be read, holds no state, or whose header disagrees with the manifest (mode, seed) is listed
/// in summary.json with `"usable": false` and the reason, and left out of the measures; a recording that ends
/// truncated or has corrupt records is used and flagged (`recording_end`, `corrupt_records`).
/// @throws util::InputError on a bad manifest or scenario; std::runtime_error if no flight is usable or an
///         output cannot be written.
ExperimentReport WriteExperimentReport(const std::string& run_dir, const RecordingLoader& load);

/// The keys of summary.json that are measurements of the machine (compute time, latency), not of the flight:
/// two runs with the same seeds agree on every other value (lockstep).
const std::vector<std::string>& MachineDependentSummaryKeys();
/// A copy of `summary` without the MachineDependentSummaryKeys at any depth and without "created_utc".
nlohmann::json WithoutMachineDependentKeys(const nlohmann::json& summary);

}  // namespace skyshield::cli
