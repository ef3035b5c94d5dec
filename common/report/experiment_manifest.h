#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "metrics/flight_analysis.h"

// The run directory of `skyshield experiment` (README "The experiment"):
//   manifest.json        this manifest: what was flown, where the recordings are
//   scenario.textproto   a copy of the scenario flown
//   recordings/          one recording per flight (`skyshield record` format)
//   logs/                the services' logs per flight
//   summary.json, figures/, index.html   written by WriteExperimentReport from the above alone

namespace skyshield::report {

struct ExperimentManifest {
  static constexpr int kFormatVersion = 1;
  std::string scenario_name;
  std::string scenario_file = "scenario.textproto";  ///< relative to the run directory
  std::string created_utc;                           ///< ISO 8601, when the experiment started
  std::string timing = "lockstep";                   ///< lockstep | real_time
  std::vector<metrics::FlightRun> flights;
};

nlohmann::json ManifestToJson(const ExperimentManifest& manifest);
/// @throws util::InputError naming the field on a missing or wrong-typed field, an unknown key, an unknown
///         mode, a format version other than kFormatVersion, an absolute or escaping ("..") path, no flights, or
///         two flights with the same mode and index or the same recording.
ExperimentManifest ManifestFromJson(const nlohmann::json& json);

/// Reads <run_dir>/manifest.json.
/// @throws util::InputError if the file cannot be read, is not JSON, or as ManifestFromJson.
ExperimentManifest ReadManifest(const std::string& run_dir);
/// Writes <run_dir>/manifest.json atomically (a temporary file renamed over it).
/// @throws std::runtime_error if it cannot be written.
void WriteManifest(const std::string& run_dir, const ExperimentManifest& manifest);

/// The modes an experiment knows, in report order (restrictive, fixed_box, learned).
const std::vector<config::ShieldMode>& ExperimentModes();

}  // namespace skyshield::report
