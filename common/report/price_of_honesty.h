#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "dynamics/prediction_model.h"
#include "metrics/flight_trace.h"
#include "metrics/safe_ratio_grid.h"
#include "metrics/verdict_validity.h"
#include "shield/reachability_shield.h"

// The price of honesty (README "Reading the result honestly"), DDS-free: recorded flights re-decided offline by the
// shield (common/shield) under other bound rules, measuring for each rule the canyon safe ratio (paper §VI) and
// the verdict validity (DESIGN §3) of its own safe verdicts. The states are the recorded ones (nothing is flown
// again), so the curve says what each rule would have proven on the same states. `skyshield report` re-decides
// the learned mode's flights (summary.json "price_of_honesty", figures/price_of_honesty); the offline tool
// tests/report/price_of_honesty_main.cc prints a longer list of rules.
//
// Rules:
//   fixed box s:  W = s · the worst-case envelope, every step (state-independent);
//   DLU k:        W_i = [μ̂_i − k σ̂_i, μ̂_i + k σ̂_i] ∩ envelope on the dimensions the DLU learned at that step (the
//                 recorded μ̂, σ̂ of a LEARNED bounds sample), the envelope elsewhere and at steps without one.
// As in the live verifier, the footprint grows by κ σ̂ of the recorded state, and a verdict is counted where the
// safe ratio counts it (a command that answered a proposal, followed by a later state). DLU k = 3 re-makes the
// paper rule's verdicts (PAPER_K3 flights), fixed box 1.0 the restrictive mode's.

namespace skyshield::report {

struct HonestyRule {
  enum class Kind { kFixedBox, kDluSigma };
  Kind kind = Kind::kFixedBox;
  double parameter = 1.0;  ///< s of the fixed box, k of the DLU rule

  /// "fixed_box" or "dlu_k" (summary.json's `rule`).
  std::string Name() const;
  /// "fixed box 0.35 × envelope", "DLU μ̂ ± 3σ̂" (figure legends, the page).
  std::string Label() const;
};

/// The report's rules: fixed box at 0.3, 0.35, 0.4, 0.5, 0.7, 1.0 of the envelope; the DLU's μ̂ ± kσ̂ at k = 2, 3, 4, 6.
std::vector<HonestyRule> DefaultHonestyRules();

/// One rule's re-decision over the flights added so far.
struct HonestyOutcome {
  HonestyRule rule;
  metrics::SafeRatioGrid grid;        ///< the rule's verdicts at the measured xy (as the safe ratio counts them)
  metrics::RegionValidity validity;   ///< of the rule's safe verdicts, with the rule's boxes
  int64_t verdicts = 0;               ///< verdicts counted (answered a proposal, followed by a later state)
  int64_t safe = 0;                   ///< of those, safe under the rule
  int64_t agree_with_recording = 0;   ///< of those, the same verdict as the recorded command

  double SafeShare() const;
  double Agreement() const;  ///< agree_with_recording / verdicts; NaN without a verdict
};

/// Re-decides flights under a list of rules, one flight at a time (so that a report need not hold every trace).
class PriceOfHonesty {
 public:
  /// @param model the model the shield and the traces' w use (the verifier's); the attitude states of the lag model
  ///        get the recorded state's attitude and W ±prediction_model.attitude_disturbance_rad, as in the verifier.
  /// @throws std::invalid_argument if `rules` is empty or a parameter is not finite and >= 0.
  PriceOfHonesty(const config::Scenario& scenario, const dynamics::PredictionModel& model, std::vector<HonestyRule> rules);

  /// Re-decides every proposal of `trace` under every rule and adds the verdicts and their validity.
  void AddFlight(const metrics::FlightTrace& trace);

  int flights() const { return flights_; }
  const std::vector<HonestyOutcome>& outcomes() const { return outcomes_; }

 private:
  const config::Scenario& scenario_;
  dynamics::PredictionModel model_;
  shield::ReachabilityShield shield_;
  Eigen::VectorXd W_lower_, W_upper_;  ///< the rule's box in the model's coordinates (storage reused)
  Eigen::VectorXd floored_lower_, floored_upper_;  ///< the rule's box after the verifier's floor and clip
  dynamics::Input hover_;
  std::vector<HonestyOutcome> outcomes_;
  int flights_ = 0;
};

/// The box `rule` gives at `step` (see the header comment).
metrics::DisturbanceBox HonestyBox(const HonestyRule& rule, const metrics::FlightStep& step, const sim::DisturbanceEnvelope& envelope,
                                   const std::vector<int>& learned_dimensions);

/// summary.json's "price_of_honesty": one object per rule, in the rules' order: {rule, parameter, label,
/// canyon_safe_ratio, canyon_cells, verdict_validity (whole flight), verdict_validity_open_space,
/// verdict_validity_narrow_part, safe_verdicts (safe verdicts counted as the safe ratio counts them),
/// decided_safe_verdicts (of those, the ones whose window was observed), verdicts, safe_share,
/// agree_with_recorded}; null where undefined.
nlohmann::json PriceOfHonestyToJson(const PriceOfHonesty& price, const metrics::XyRegion& region);

}  // namespace skyshield::report
