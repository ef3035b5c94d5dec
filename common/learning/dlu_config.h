#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/learning_types.h"
#include "learning/sgd_regressor.h"

// Configuration and published result of the disturbance learning unit (paper §IV-C, DESIGN §4).

namespace skyshield::learning {

/// Where a set of published bounds came from.
enum class BoundsKind {
  /// From the learned models: [μ̂ − kσ̂, μ̂ + kσ̂] clipped into the worst-case envelope.
  LEARNED,
  /// The a-priori worst-case envelope, because the unit is restrictive (the paper's baseline), or
  /// its model is stale (the history since the last ResetHistory() is too short to form the
  /// features) or has failed and is re-learning. Failed: an update overflowed, or a prediction was
  /// non-finite or contradicted the envelope (μ̂ more than one envelope width outside it, or σ̂
  /// larger than its width).
  WORST_CASE,
  /// The a-priori worst-case envelope, because the models have not yet trained on enough samples.
  WARMUP,
};

/// "LEARNED", "WORST_CASE" or "WARMUP".
const char* BoundsKindName(BoundsKind kind);

/// A per-step disturbance box W = [lower, upper] ⊂ R⁶ for each of the next N steps (the W of paper
/// eq. (12)). Learned dimensions carry the model's μ̂ and σ̂ (σ̂ >= 0); the others, and every
/// dimension when kind != LEARNED, carry the envelope: mean = its midpoint, std = half-width / k.
struct DisturbanceBounds {
  State lower = State::Zero();
  State upper = State::Zero();
  State mean = State::Zero();
  State std = State::Zero();
  BoundsKind kind = BoundsKind::WARMUP;

  /// upper − lower.
  State Width() const { return upper - lower; }
  /// lower_i <= w_i <= upper_i for every i.
  bool Contains(const State& w) const;
};

/// How the learned bounds' scale k of [μ̂ − kσ̂, μ̂ + kσ̂] is chosen, per learned dimension (the learned mode's
/// bound rule; the restrictive mode ignores it). Clipped into the worst-case envelope whatever the rule.
enum class BoundRule {
  /// The paper's rule (§IV-C): k = k_sigma, 3 by default.
  kPaperK3,
  /// A sliding-window split-conformal k aimed at per-step coverage (KSigmaCalibrationConfig).
  kWindowedCoverage,
  /// Adaptive conformal inference aimed at verdict validity (ValidityCalibrationConfig, DESIGN §3–§4).
  kCalibrated,
};

/// "PAPER_K3", "WINDOWED_COVERAGE" or "CALIBRATED" (the scenario's spelling). With ParseBoundRule, the one
/// conversion between a rule and its text.
const char* BoundRuleName(BoundRule rule);
/// The rule named by BoundRuleName (exact spelling); false, and `rule` untouched, for any other text.
bool ParseBoundRule(const std::string& name, BoundRule* rule);

/// Online calibration of k aimed at verdict validity (beyond the paper; BoundRule::kCalibrated), per learned
/// dimension i, by adaptive conformal inference (AdaptiveConformalScale, Gibbs & Candès 2021):
///     k_i ← clamp(k_i + γ (miss_i − α), k_min, k_max),   α = (1 − target_validity) / (learned dimensions),
/// evaluated when the N-step window of a past LEARNED box closes: miss_i = 1 iff any of the N disturbances
/// w_{t..t+N−1} measured after the box W_t was published has its component i outside [W_t.lower_i,
/// W_t.upper_i] (the box as published, after clipping). A safe verdict's proof needs all N w in W_t (DESIGN §3);
/// by the union bound over the learned dimensions a per-dimension window miss rate α gives a box validity of at
/// least 1 − (learned dimensions) α = target_validity, if the fixed bounds of the other dimensions hold.
/// Every LEARNED box is scored, not only those of safe verdicts (the DLU does not see verdicts). k starts at
/// k_sigma.
struct ValidityCalibrationConfig {
  double target_validity = 0.99;
  double gamma = 0.05;
  double k_min = 0.5;
  double k_max = 20.0;

  /// @throws std::invalid_argument if target_validity is not in (0, 1).
  /// @throws std::invalid_argument if gamma is not finite and > 0.
  /// @throws std::invalid_argument if k_min is not > 0 or k_max < k_min (or either is non-finite).
  void Validate() const;
};

/// Optional online calibration of k (beyond the paper; BoundRule::kWindowedCoverage): per learned dimension,
/// k is the smallest value such that at least `target_coverage` of the normalized residuals
/// |w_t − μ̂_t| / σ̂_t of the last `window` steps with learned bounds fall within k (a split-conformal
/// quantile, Vovk et al. 2005, over a sliding window), clamped into [k_min, k_max]. Until `min_samples`
/// residuals are in the window the configured k is used.
struct KSigmaCalibrationConfig {
  double target_coverage = 0.99;
  int window = 200;
  int min_samples = 50;
  double k_min = 1.0;
  double k_max = 10.0;

  /// @throws std::invalid_argument if target_coverage is not in (0, 1).
  /// @throws std::invalid_argument if window < 1.
  /// @throws std::invalid_argument if min_samples is not in [1, window].
  /// @throws std::invalid_argument if k_min is not > 0 or k_max < k_min (or either is non-finite).
  void Validate() const;
};

/// Configuration of the disturbance learning unit.
struct DluConfig {
  /// Prediction horizon N in steps (paper §IV-C).
  int horizon = 10;
  /// Disturbance components with a learned model (indices into x = [x y z vx vy vz]); the others
  /// keep the envelope. Default: the three velocity components.
  std::vector<int> learned_dimensions = {3, 4, 5};
  /// k of [μ̂ − kσ̂, μ̂ + kσ̂] (the paper's 3); the initial and fallback k of the calibrated rules.
  double k_sigma = 3.0;
  /// How k is chosen (the paper's fixed k_sigma by default).
  BoundRule bound_rule = BoundRule::kPaperK3;
  /// Always publish the worst-case envelope (the paper's restrictive baseline).
  bool restrictive = false;
  /// A-priori worst-case per-step disturbance envelope (m and m/s per step). Placeholders: derive
  /// the real one from measured w_t with margin (DESIGN §6).
  State worst_case_lower = (State() << -0.002, -0.002, -0.002, -0.05, -0.05, -0.05).finished();
  State worst_case_upper = (State() << 0.002, 0.002, 0.002, 0.05, 0.05, 0.05).finished();
  /// Training samples each model must have seen before its bounds are published (warm-up).
  int min_training_samples = 50;
  /// Observations with any |state entry| or |input entry| above this are rejected as implausible:
  /// finite garbage (e.g. a corrupted sample) that would overflow the disturbance or the
  /// standardizer's statistics. Units as the state and input (m, m/s, N, rad).
  double max_abs_value = 1e6;
  /// States kept in the experience log (>= 2N + 1).
  int log_capacity = 256;
  /// Fit the regressors to targets centred by their running mean ȳ and predict ȳ + f(z) (beyond
  /// the paper; see DisturbanceLearningUnit). false gives the plain standardizer + SGDRegressor
  /// pipeline on the raw targets.
  bool center_targets = true;
  /// The SGD regressors' hyper-parameters (one regressor for μ̂ and one for σ̂ per dimension).
  SgdRegressorConfig sgd;
  /// BoundRule::kWindowedCoverage's parameters.
  KSigmaCalibrationConfig calibration;
  /// BoundRule::kCalibrated's parameters.
  ValidityCalibrationConfig validity_calibration;

  /// The per-dimension window miss target α of BoundRule::kCalibrated: (1 − target_validity) / (number of
  /// learned dimensions), or 1 − target_validity without learned dimensions.
  double PerDimensionWindowMissTarget() const;

  /// @throws std::invalid_argument if horizon < 1.
  /// @throws std::invalid_argument if learned_dimensions has an index outside [0, 6) or a repeat.
  /// @throws std::invalid_argument if k_sigma is not finite and > 0.
  /// @throws std::invalid_argument if the envelope is non-finite or lower_i > upper_i.
  /// @throws std::invalid_argument if min_training_samples < 1.
  /// @throws std::invalid_argument if max_abs_value is not finite and > 0.
  /// @throws std::invalid_argument if log_capacity < 2 * horizon + 1.
  /// @throws std::invalid_argument if sgd.Validate(), calibration.Validate() or validity_calibration.Validate()
  ///         throws.
  void Validate() const;
};

}  // namespace skyshield::learning
