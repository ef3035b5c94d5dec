#pragma once

#include <optional>

#include "config/scenario.h"
#include "learning/window_validity.h"
#include "metrics/flight_trace.h"

// Verdict validity of one flight (DESIGN §3 "Whether the proof held"), from its recording alone: for every
// safe verdict at step k, whether the next N measured disturbances w_k … w_{k+N−1} (paper §III-B, on the
// estimated states, the w the DLU learns from) all lay in the box W_k that verdict used. Coverage asks the
// weaker per-step question (w_k ∈ W_k); the proof of a safe verdict needs all N.

namespace skyshield::metrics {

/// Verdict validity of the safe verdicts whose step lies in each region, as the disturbance statistics of
/// `skyshield fly` are split (sim::CanyonRegions, at the measured y of the verdict's step), with per-step
/// coverage of the same steps beside it.
struct RegionValidity {
  learning::ValidityCounts whole_flight;
  learning::ValidityCounts open_space;   ///< y < entrance_y_m
  learning::ValidityCounts narrow_part;  ///< narrow_y_min_m <= y <= narrow_y_max_m

  void Merge(const RegionValidity& other);
};

/// A box W = [lower, upper] ⊂ R⁶.
struct DisturbanceBox {
  dynamics::State lower = dynamics::State::Zero();
  dynamics::State upper = dynamics::State::Zero();
};

/// The box the verdict of `step` used, as far as the recording shows it: the bounds sample for the step if
/// its kind is the kind the command reports; else the worst-case envelope if the command reports WORST_CASE
/// (the verifier's fallback when bounds are missing or stale is the scenario's envelope); else unknown (the
/// verifier used an older sample, and the recording does not say which). Empty without a command.
std::optional<DisturbanceBox> BoxUsedByVerdict(const FlightStep& step, const sim::DisturbanceEnvelope& envelope);

/// Whether the drone was on or near the floor during the step from `step` to `next` (the linear model does
/// not describe a floor contact): the true altitude (truth sample; the measured one without truth) at
/// either end within kGroundMarginM of the rest height floor_z + footprint_z.
bool NearGroundBetween(const FlightStep& step, const FlightStep& next, double rest_z_m);
inline constexpr double kGroundMarginM = 0.01;

/// Which steps open a window.
enum class WindowSelection {
  /// The safe verdicts (verdict validity, DESIGN §3).
  kSafeVerdicts,
  /// Every step whose bounds sample is LEARNED, with that box, whatever the verdict: the windows the DLU's
  /// CALIBRATED bound rule scores (the validity a safe verdict would have had on each learned box).
  kLearnedBoxes,
};

/// Verdict validity of one flight (selection kSafeVerdicts; with kLearnedBoxes the same over every LEARNED box). The verdicts counted are those the safe ratio counts (a command that
/// answered a proposal, followed by a later state) and were safe. Each opens a window with the box it used
/// (BoxUsedByVerdict); each step's w_k closes the windows that have seen N values
/// (learning::WindowValidityTracker). A step without w_k (its successor state missing or non-finite) or with
/// a floor contact (NearGroundBetween) makes every window open across it undecidable; windows open at the
/// flight's end are undecidable; a verdict whose box is unknown is undecidable at once.
/// @param horizon N of the shield (scenario.shield.horizon_steps).
/// @throws std::invalid_argument if horizon < 1.
RegionValidity MeasureVerdictValidity(const FlightTrace& trace, int horizon, const config::Scenario& scenario,
                                      WindowSelection selection = WindowSelection::kSafeVerdicts);

}  // namespace skyshield::metrics
