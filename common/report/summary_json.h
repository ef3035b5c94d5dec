#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "learning/disturbance_coverage.h"
#include "metrics/flight_analysis.h"
#include "metrics/flight_metrics.h"
#include "metrics/mode_summary.h"
#include "metrics/safe_ratio_grid.h"

// The measures of common/metrics as JSON: the objects of summary.json (README "The experiment") and of
// `skyshield fly --stack dds`'s summary line, and which of their keys measure the machine rather than the flight.

namespace skyshield::report {

/// {steps, completed, collided, min_clearance_m, duration_s, tracking_error_m, commands, safe, replaced,
///  failsafe_steps, learned_bounds_steps, safe_share, verify_time_us_p50/p99, loop_latency_ms_p50/p99}.
nlohmann::json FlightMetricsToJson(const metrics::FlightMetrics& metrics);
/// {steps, all_components, per_component: [6]}; shares null where no step was counted.
nlohmann::json CoverageToJson(const learning::CoverageCounts& coverage);
/// The state estimate against the truth: velocity and position error RMS and max per axis, and the share of steps
/// whose true position left the shield's grown footprint margin (nulls without truth).
nlohmann::json EstimateAccuracyToJson(const metrics::EstimateAccuracy& accuracy);
/// {validity, safe_verdicts, valid, invalid, undecidable, undecidable_share, undecidable_reasons {end_of_flight,
///  missing_state, ground_contact, unknown_box}, missed_per_component [6] (share of the decided windows that
///  missed in component i), per_value_miss_rate, implied_per_value_miss_rate}; shares null where undefined.
nlohmann::json ValidityToJson(const learning::ValidityCounts& validity);
/// {whole_flight, open_space, narrow_part}: ValidityToJson of each.
nlohmann::json RegionValidityToJson(const metrics::RegionValidity& validity);
/// {mean_cell_safe_ratio, nonempty_cells, verdicts, safe_verdicts}.
nlohmann::json RegionRatioToJson(const metrics::SafeRatioGrid::RegionRatio& region);
/// One mode's object of summary.json "modes".
nlohmann::json ModeSummaryToJson(const metrics::ModeSummary& summary);
/// One usable flight's object of summary.json "flights" (without the recording notes of the report).
nlohmann::json FlightAnalysisToJson(const metrics::FlightAnalysis& flight);

/// The keys of summary.json that are measurements of the machine (compute time, latency), not of the flight:
/// two runs with the same seeds agree on every other value (lockstep).
const std::vector<std::string>& MachineDependentSummaryKeys();
/// A copy of `summary` without the MachineDependentSummaryKeys at any depth and without "created_utc".
nlohmann::json WithoutMachineDependentKeys(const nlohmann::json& summary);

}  // namespace skyshield::report
