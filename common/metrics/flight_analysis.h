#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "learning/disturbance_coverage.h"
#include "loop/loop_sample.h"
#include "metrics/estimate_accuracy.h"
#include "metrics/flight_metrics.h"
#include "metrics/flight_trace.h"
#include "metrics/safe_ratio_grid.h"
#include "metrics/verdict_validity.h"

// The experiment's measures of one flight (paper §VI, DESIGN §7), computed from its recording alone: the
// safe-ratio grid of its verdicts, bounds coverage of the measured disturbance, verdict validity, training progress and timings.
// mode_summary.h combines the flights of one shield mode.

namespace skyshield::metrics {

/// One flight of an experiment as listed in its manifest.
struct FlightRun {
  config::ShieldMode mode = config::ShieldMode::kLearned;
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
  /// The state estimate against the truth (simulation only; no steps otherwise), κ = the scenario's
  /// shield.estimate_error_sigmas.
  EstimateAccuracy estimate;
  /// Safe verdicts whose next N measured w_k all lay in the box they used (DESIGN §3), per region.
  RegionValidity validity;
  /// The same over every step with LEARNED bounds, whatever its verdict (what the CALIBRATED rule aims at).
  RegionValidity learned_box_validity;
  std::vector<double> verify_time_us;         ///< per command
  std::vector<double> loop_latency_ms;        ///< state stamp → command stamp, per command
  TimeSeries training_loss;                   ///< the loss of each training step (at the next proposal's time)
  TimeSeries training_steps_over_time;        ///< the policy's training step count at each proposal
};

/// Analyses one flight. `trace` and `samples` are the same flight; the evaluation region is the scenario's.
FlightAnalysis AnalyzeFlight(const FlightRun& run, const std::vector<loop::TimedSample>& samples, const FlightTrace& trace,
                             const config::Scenario& scenario);

/// The XY region the scenario evaluates (its world's evaluation_region).
XyRegion EvaluationRegionOf(const config::Scenario& scenario);

}  // namespace skyshield::metrics
