#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "config/scenario.h"
#include "learning/disturbance_coverage.h"
#include "metrics/flight_analysis.h"
#include "metrics/safe_ratio_grid.h"

// The experiment's measures of one shield mode (paper §VI, DESIGN §7): its flights' verdicts in one grid (the
// paper's canyon safe ratio), coverage, verdict validity, training, tracking and timings. report/summary_json.h writes it into
// summary.json; `skyshield experiment` prints from it.

namespace skyshield::metrics {

/// The measures of all flights of one mode. The canyon safe ratio is the paper's: the verdicts of all flights in
/// one 2 cm grid, the mean over its non-empty cells in the evaluation region of safe / all.
struct ModeSummary {
  config::ShieldMode mode = config::ShieldMode::kLearned;
  /// The learned mode's bound rule (the scenario's dlu.bound_rule); empty for the restrictive mode, whose bounds
  /// are always the worst-case envelope, and the fixed-box mode, whose bounds are always the scenario's fixed_box.
  std::optional<learning::BoundRule> bound_rule;
  std::vector<uint64_t> seeds;
  int flights = 0;
  int completed = 0;
  int collisions = 0;                  ///< flights that collided
  SafeRatioGrid grid;                  ///< all flights' verdicts
  SafeRatioGrid::RegionRatio canyon;
  double safe_share = 0.0;             ///< safe verdicts / verdicts, whole flights; NaN without verdicts
  int64_t verdicts = 0;
  int64_t training_steps = 0;          ///< summed over the flights
  int64_t skipped_training_steps = 0;
  learning::CoverageCounts coverage;
  learning::CoverageCounts learned_coverage;
  learning::CoverageCounts worst_case_coverage;
  EstimateAccuracy estimate;           ///< the state estimate against the truth, all flights
  /// Verdict validity of all flights' safe verdicts, per region (verdict_validity.h).
  RegionValidity validity;
  RegionValidity learned_box_validity;  ///< every LEARNED box's window, whatever the verdict
  double tracking_error_m = 0.0;       ///< mean of the RMS tracking errors of the flights that tracked any step; NaN if none
  double min_clearance_m = 0.0;        ///< smallest of the flights with truth; NaN if none had truth
  double verify_time_us_p50 = 0.0, verify_time_us_p99 = 0.0;    ///< over all commands of the mode
  double loop_latency_ms_p50 = 0.0, loop_latency_ms_p99 = 0.0;
};

/// @param region the evaluation region (EvaluationRegionOf).
/// @param bound_rule the DLU's bound rule; recorded for the learned mode only.
/// @throws std::invalid_argument if `flights` is empty or the flights are not all of `mode`.
ModeSummary SummarizeMode(config::ShieldMode mode, const std::vector<const FlightAnalysis*>& flights, const XyRegion& region,
                          learning::BoundRule bound_rule = learning::BoundRule::kPaperK3);

}  // namespace skyshield::metrics
