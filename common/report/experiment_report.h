#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "metrics/flight_analysis.h"
#include "metrics/loaded_recording.h"
#include "metrics/mode_summary.h"

// An experiment's report (paper §VI, DESIGN §7, README "The experiment"): the measures of common/metrics over a
// run directory's recordings, written as summary.json, figures/ and index.html.

namespace skyshield::report {

/// Reads one recording of a flight of `scenario` (validation uses its input box). @throws std::runtime_error if
/// it cannot.
using RecordingLoader =
    std::function<metrics::LoadedRecording(const std::string& path, const config::Scenario& scenario)>;

/// What the loader dropped from a usable flight's recording.
struct RecordingNotes {
  std::string end = "clean";  ///< clean | truncated | unreadable
  uint64_t corrupt_records = 0;
  uint64_t undecodable_samples = 0;
  uint64_t rejected_samples = 0;
};

/// One flight of the manifest as the report saw it: analysed, or not usable and why.
struct ReportedFlight {
  metrics::FlightRun run;
  std::optional<metrics::FlightAnalysis> analysis;  ///< empty: not usable
  RecordingNotes recording;                         ///< usable flights only
  std::string problem;                              ///< not usable flights only
  bool usable() const { return analysis.has_value(); }
};

struct ExperimentReport {
  std::vector<metrics::ModeSummary> modes;  ///< the modes flown, in report order (ExperimentModes)
  std::vector<ReportedFlight> flights;      ///< the usable ones in manifest order, then the others (summary.json order)
  nlohmann::json summary;                   ///< what summary.json holds
  std::vector<std::string> files;           ///< every file written, relative to the run directory
  /// The price of honesty's re-decision (price_of_honesty.h): the learned mode's usable flights under
  /// DefaultHonestyRules; 0 flights when the run has no learned flight (summary.json's list is then empty).
  int price_of_honesty_flights = 0;
  double price_of_honesty_seconds = 0.0;  ///< its wall time (not in summary.json: it measures the machine)
};

/// Computes an experiment's measures and draws its figures from the run directory alone (manifest.json, the
/// scenario copy, the recordings; experiment_manifest.h) and writes summary.json, figures/ and index.html
/// into it. The learned mode's flights are re-decided under other bound rules (the price of honesty:
/// summary.json "price_of_honesty", figures/price_of_honesty). A flight whose recording cannot be read, holds no state, or whose header disagrees with the
/// manifest (mode, seed) is listed in summary.json with `"usable": false` and the reason, and left out of the
/// measures; a recording that ends truncated or has corrupt records is used and flagged (`recording_end`,
/// `corrupt_records`).
/// @throws util::InputError on a bad manifest or scenario; std::runtime_error if no flight is usable or an
///         output cannot be written.
ExperimentReport WriteExperimentReport(const std::string& run_dir, const RecordingLoader& load);

/// What makes a report's data incomplete, one line per flight: a flight that is not usable ("<recording> not
/// usable: <why>"), or whose recording ended truncated or unreadable or had corrupt records ("<recording>:
/// recording truncated, 2 corrupt records"). Empty when every flight's recording is whole. `skyshield
/// experiment` and `skyshield report` fail (exit 1) when it is not empty.
std::vector<std::string> IncompleteFlights(const ExperimentReport& report);

}  // namespace skyshield::report
