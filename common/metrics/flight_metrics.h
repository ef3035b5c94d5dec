#pragma once

#include <cstdint>
#include <vector>

#include "loop/loop_sample.h"

// Per-flight measures (DESIGN §7): completion, collisions, tracking, verdict counts and timings of one flight,
// from its samples alone (a recording or a live capture).

namespace skyshield::metrics {

/// What one flight through the services amounted to, computed from its samples (a recording or a live
/// capture) alone.
struct FlightMetrics {
  uint64_t steps = 0;                ///< states seen
  bool completed = false;            ///< a goal with plan_complete arrived and the drone did not collide
  bool collided = false;
  double min_clearance_m = 0.0;      ///< smallest footprint-to-wall clearance of any step (truth); 0 without truth
  uint64_t truth_samples = 0;        ///< truth samples seen (0: a hardware flight, or none recorded)
  double duration_s = 0.0;           ///< simulated time of the last state
  double tracking_error_m = 0.0;     ///< RMS ‖p_true − p_goal‖ over the traverse (plan indices 1 … last − 1); 0 if none
  uint64_t tracked_steps = 0;        ///< steps the tracking error is over
  uint64_t commands = 0;            ///< commands a later state followed (the last state's command is never applied)
  uint64_t safe = 0;                 ///< commands whose verdict was safe (the policy's action applied)
  uint64_t replaced = 0;             ///< commands that carried the backup
  uint64_t failsafe_steps = 0;       ///< steps the gateway flew with its own fail-safe
  uint64_t learned_bounds = 0;       ///< commands decided with LEARNED bounds
  double verify_time_us_p50 = 0.0;
  double verify_time_us_p99 = 0.0;
  /// The recorder's receive time of state(k) → of command(k): both on the recorder's one clock, so the figure
  /// holds when the services run on hosts whose clocks differ (the samples' own stamps are each their writer's
  /// clock and are never subtracted across services).
  double loop_latency_ms_p50 = 0.0;
  double loop_latency_ms_p99 = 0.0;
  /// The gateway's own-clock round trip (state(k) published → command(k) taken), from its last health sample
  /// (HealthReport::latency_us_*); 0 when no gateway health was recorded.
  double gateway_round_trip_ms_p50 = 0.0;
  double gateway_round_trip_ms_p99 = 0.0;
};

/// Per command of a flight: the verifier's compute time and the loop latency, the recorder's receive time of
/// state(k) → of command(k) (commands whose state was not received have no latency); and the gateway's last
/// health figures of its own-clock round trip.
struct FlightTimings {
  std::vector<double> verify_time_us;
  std::vector<double> loop_latency_ms;
  double gateway_round_trip_ms_p50 = 0.0;
  double gateway_round_trip_ms_p99 = 0.0;
};
FlightTimings CollectFlightTimings(const std::vector<loop::TimedSample>& samples);

/// @param samples      the flight's samples of one drone, in receive order.
/// @param plan_length  goals of the flight plan (take-off, traverse goals, landing): the traverse is
///                     plan indices 1 … plan_length − 2.
/// @param timings      if given, receives the per-command timings the percentiles were computed from.
FlightMetrics ComputeFlightMetrics(const std::vector<loop::TimedSample>& samples, int plan_length, FlightTimings* timings = nullptr);

}  // namespace skyshield::metrics
