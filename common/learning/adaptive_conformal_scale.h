#pragma once

#include <cstdint>

// The scale k of the DLU's bounds [μ̂ − kσ̂, μ̂ + kσ̂] (paper §IV-C) calibrated online by adaptive conformal
// inference (beyond the paper; DESIGN §4 "Calibration").

namespace skyshield::learning {

/// Adaptive conformal inference of one scale factor (Gibbs & Candès 2021, "Adaptive conformal inference under
/// distribution shift", NeurIPS; the update on the threshold itself is the quantile-tracking form of
/// Angelopoulos, Candès & Tibshirani 2023, "Conformal PID control for time series prediction", §2):
///
///     k_{t+1} = clamp(k_t + γ (miss_t − α), k_min, k_max)
///
/// with miss_t ∈ {0, 1} the outcome of the t-th scored prediction. A miss widens the bounds by γ(1 − α), a hit
/// narrows them by γα.
///
/// ### Guarantee
/// Summing the update over T outcomes without clamping, Σ_t (miss_t − α) = (k_T − k_0)/γ, so for any sequence
/// of outcomes, chosen adversarially, with delayed feedback or under distribution shift,
///     | (1/T) Σ_t miss_t − α | <= (k_max − k_min) / (γ T)
/// (the argument of Gibbs & Candès 2021, Prop. 4.1, and Angelopoulos et al. 2023, Prop. 1). The clamp adds only at k_min (steps of γα) and at k_max, which is reached
/// only if misses persist with bounds that already span the envelope (the envelope itself is not a bound).
class AdaptiveConformalScale {
 public:
  /// @param alpha target miss rate α in (0, 1).
  /// @param gamma step size γ > 0.
  /// @param k_initial k_0, clamped into [k_min, k_max].
  /// @param k_min, k_max the range of k, 0 < k_min <= k_max.
  /// @throws std::invalid_argument if alpha is not in (0, 1), gamma is not finite and > 0, k_initial is not
  ///         finite, or k_min, k_max are not finite with 0 < k_min <= k_max.
  AdaptiveConformalScale(double alpha, double gamma, double k_initial, double k_min, double k_max);

  /// One scored prediction: k ← clamp(k + γ (miss − α)).
  void Update(bool miss);

  double k() const { return k_; }
  double alpha() const { return alpha_; }
  std::int64_t updates() const { return updates_; }
  std::int64_t misses() const { return misses_; }
  /// misses / updates; NaN before the first update.
  double MissRate() const;

 private:
  double alpha_, gamma_, k_min_, k_max_;
  double k_;
  std::int64_t updates_ = 0;
  std::int64_t misses_ = 0;
};

}  // namespace skyshield::learning
