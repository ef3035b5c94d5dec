#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/quadrotor_params.h"
#include "sim/closed_loop_flight.h"
#include "sim/disturbance_envelope.h"

// The honest fixed-box baseline (DESIGN §3 "Whether the proof held"): one state-independent per-step
// disturbance box W = [−h, h], h = s · q, calibrated on held-out LQR flights so that a stated share of
// N-step windows of measured w lies inside it. The learned shield can then be compared with a box that is
// exactly as honest (the same verdict validity), not with the worst case.

namespace skyshield::sim {

/// The result of FitFixedBoxToWindowValidity and CalibrateFixedBox.
struct FixedBoxCalibration {
  /// W = [−h, h] with h = scale_factor · scale.
  DisturbanceEnvelope box;
  /// q_i = max_t |w_t,i| over the calibration samples (the box at s = 1 contains every sample).
  dynamics::State scale = dynamics::State::Zero();
  /// s ∈ [0, 1], the smallest factor reaching the target.
  double scale_factor = 1.0;
  int horizon_steps = 1;
  double target_validity = 0.99;
  /// Share of the calibration windows (N consecutive airborne w_t) whose N × 6 values lie in the box.
  double window_validity = 1.0;
  /// Share of the single values w_t,i of the calibration samples outside [−h_i, h_i].
  double value_miss_rate = 0.0;
  std::int64_t windows = 0;
  std::int64_t samples = 0;
  /// The calibration flights' seeds and how many did not complete (CalibrateFixedBox only).
  std::vector<std::uint64_t> seeds;
  int failed_flights = 0;
};

/// The smallest symmetric box [−s q, s q] (q_i = max |w_t,i|, s jointly for all six dimensions) such that
/// the share of N-step windows lying inside is >= target_validity.
///
/// A window is N consecutive samples of one segment (segments are runs of consecutive airborne steps; no
/// window crosses a segment's end); every start position is a window, so windows overlap.
///
/// ### Algorithm
/// The validity V(s) is a non-decreasing step function of s: window j lies inside iff s >= s_j, with
/// s_j = max over its N × 6 values of |w_t,i| / q_i (0 when q_i = 0). The smallest s with V(s) >= target is
/// therefore the ⌈target · windows⌉-th smallest s_j, which is the limit of a bisection on s, computed
/// exactly (deterministic, no tolerance). h = s q is then checked on the samples themselves, and s raised
/// by one ulp at a time should rounding in s · q leave a window outside.
///
/// @param segments the measured w_t, one vector per run of consecutive airborne steps.
/// @throws std::invalid_argument if horizon_steps < 1, target_validity is not in (0, 1], a sample is
///         non-finite, or no segment is at least horizon_steps long.
FixedBoxCalibration FitFixedBoxToWindowValidity(const std::vector<std::vector<dynamics::State>>& segments,
                                                int horizon_steps, double target_validity);

/// Flies the LQR through the plan once per seed (FlyWithLqr, no envelope check), splits the measured w_t
/// of the airborne steps (ground-contact steps excluded, as in CalibrateEnvelope) into segments of
/// consecutive steps and returns FitFixedBoxToWindowValidity.
/// @throws std::invalid_argument if seeds is empty, or as FitFixedBoxToWindowValidity and FlyWithLqr.
FixedBoxCalibration CalibrateFixedBox(const FlightSetup& setup, const std::vector<std::uint64_t>& seeds,
                                      int horizon_steps, double target_validity);

/// Share of the N-step windows of `segments` whose values all lie in [lower, upper] (the calibration's
/// measure, for a box of any shape), and the windows counted.
struct WindowValidityOfBox {
  double validity = 1.0;
  std::int64_t windows = 0;
};
WindowValidityOfBox MeasureWindowValidityOfBox(const std::vector<std::vector<dynamics::State>>& segments,
                                               int horizon_steps, const dynamics::State& lower,
                                               const dynamics::State& upper);

}  // namespace skyshield::sim
