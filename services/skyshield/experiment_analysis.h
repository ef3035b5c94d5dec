#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "flight_metrics.h"
#include "flight_trace.h"
#include "learning/disturbance_coverage.h"
#include "safe_ratio_grid.h"

// The experiment's measures (paper §VI, DESIGN §7), computed from recordings alone: per flight, then per mode.

namespace skyshield::cli {

/// One flight of an experiment as listed in its manifest.
struct FlightRun {
  std::string mode;       ///< "restrictive" | "learned"
  int index = 0;          ///< 0-based within the mode
  uint64_t seed = 0;      ///< simulation seed (policy seeds are offset by it)
  std::string recording;  ///< path relative to the run directory
};

/// A series sampled once per control step (time in s of simulated time).
struct TimeSeries {
  std::vector<double> t_s;
  std::vector<double> value;
};

/// What one flight amounted to.
struct FlightAnalysis {
  FlightRun run;
  FlightMetrics metrics;
  /// Verdicts on proposals (commands with proposal_received) at the measured drone centre of their step.
  SafeRatioGrid grid;
  SafeRatioGrid::RegionRatio canyon;         ///< grid restricted to the evaluation region
  int64_t verdicts = 0;                       ///< verdicts on proposals (all of the flight)
  int64_t safe_verdicts = 0;
  int64_t training_steps = 0;                 ///< the policy's count at its proposal for the last state but one
  int64_t skipped_training_steps = 0;
  /// Measured w_k against the bounds used for step k (all kinds), and against the worst-case envelope.
  learning::CoverageCounts coverage;
  learning::CoverageCounts learned_coverage;  ///< the steps whose bounds were LEARNED (the DLU's own figure)
  learning::CoverageCounts worst_case_coverage;
  std::vector<double> verify_time_us;         ///< per command
  std::vector<double> loop_latency_ms;        ///< state stamp → command stamp, per command
  TimeSeries training_loss;                   ///< the loss of each training step (at the next proposal's time)
  TimeSeries training_steps_over_time;        ///< the policy's training step count at each proposal
};

/// Analyses one flight. `trace` and `samples` are the same flight; `region` is the evaluation region.
FlightAnalysis AnalyzeFlight(const FlightRun& run, const std::vector<TimedSample>& samples, const FlightTrace& trace,
                             const config::Scenario& scenario);

/// The measures of all flights of one mode. The canyon safe ratio is the paper's: the verdicts of all flights in
/// one 2 cm grid, the mean over its non-empty cells in the evaluation region of safe / all.
struct ModeSummary {
  std::string mode;
  std::vector<uint64_t> seeds;
  int flights = 0;
  int completed = 0;
  int collisions = 0;                  ///< flights that collided
  SafeRatioGrid grid;                  ///< all flights' verdicts
  SafeRatioGrid::RegionRatio canyon;
  double safe_share = 0.0;             ///< safe verdicts / verdicts, whole flights
  int64_t verdicts = 0;
  int64_t training_steps = 0;          ///< summed over the flights
  int64_t skipped_training_steps = 0;
  learning::CoverageCounts coverage;
  learning::CoverageCounts learned_coverage;
  learning::CoverageCounts worst_case_coverage;
  double tracking_error_m = 0.0;       ///< mean of the RMS tracking errors of the flights that tracked any step; NaN if none
  double min_clearance_m = 0.0;        ///< smallest of the flights with truth; NaN if none had truth
  double verify_time_us_p50 = 0.0, verify_time_us_p99 = 0.0;    ///< over all commands of the mode
  double loop_latency_ms_p50 = 0.0, loop_latency_ms_p99 = 0.0;
};

/// @param region the evaluation region (EvaluationRegionOf).
/// @throws std::invalid_argument if `flights` is empty or the flights are not all of `mode`.
ModeSummary SummarizeMode(const std::string& mode, const std::vector<const FlightAnalysis*>& flights, const XyRegion& region);

/// The XY region the scenario evaluates (its world's evaluation_region).
XyRegion EvaluationRegionOf(const config::Scenario& scenario);

nlohmann::json ModeSummaryToJson(const ModeSummary& summary);
nlohmann::json FlightAnalysisToJson(const FlightAnalysis& flight);

}  // namespace skyshield::cli
