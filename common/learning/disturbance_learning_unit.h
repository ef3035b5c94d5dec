#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "learning/adaptive_conformal_scale.h"
#include "learning/disturbance_coverage.h"
#include "learning/dlu_config.h"
#include "learning/experience_log.h"
#include "learning/k_sigma_calibrator.h"
#include "learning/learning_types.h"
#include "learning/online_standard_scaler.h"
#include "learning/sgd_regressor.h"
#include "learning/window_validity.h"

// The disturbance learning unit (DLU) of paper §IV-C (DESIGN §4): learns online, from the flight's
// own measured disturbances, a per-step disturbance box for the next N steps.

namespace skyshield::learning {

/// Counters of a DisturbanceLearningUnit.
struct DluStatistics {
  /// Observe() calls that were accepted.
  std::int64_t observations = 0;
  /// Training samples fitted, summed over the learned dimensions.
  std::int64_t samples_trained = 0;
  /// Models that diverged or predicted a non-finite value and were re-initialized.
  std::int64_t model_failures = 0;
  /// ResetHistory() calls.
  std::int64_t history_resets = 0;
};

/// Online use, once per control step t (x_t the state just measured, u_{t−1} the input that was
/// applied since x_{t−1}):
///
///     dlu.Observe(x_t, u_{t−1});                   // logs x_t, measures w_{t−1}, trains
///     DisturbanceBounds W = dlu.PredictBounds();   // the box for w_t … w_{t+N−1}
///
/// Observe:
/// 1. measures w_{t−1} = x_t − (A_d x_{t−1} + B_d (u_{t−1} − u_hover)) and scores it against the
///    bounds that were in force for step t−1 (coverage);
/// 2. appends (x_{t−1}, u_{t−1}, w_{t−1}) to the experience log;
/// 3. for each learned dimension i, the sample taken at t − N (paper eq. (16)) has now its target
///    (eq. (17), over w_{t−N} … w_{t−1}): the feature standardizer and then the two SGD regressors
///    (μ̂_i and σ̂_i) take one partial_fit step on it (on the target minus its running mean when
///    config.center_targets, the default);
/// 4. computes the bounds for step t from the features at t:
///    [μ̂_i − k σ̂_i, μ̂_i + k σ̂_i] with σ̂_i clipped at 0, clipped into the worst-case envelope;
///    dimensions without a model keep the envelope. k per config.bound_rule: k_sigma (the paper's), the
///    windowed split-conformal k (KSigmaCalibrator), or the adaptive conformal k (BoundRule::kCalibrated):
///    there step 1 also adds w_{t−1} to the N-step windows of the LEARNED boxes published for steps
///    t−N … t−1 (WindowValidityTracker); the window of the box for t−N closes and updates k_i with
///    miss_i (ValidityCalibrationConfig), and the new LEARNED box for step t opens a window.
///
/// Why centred targets (a deliberate addition to the sklearn pipeline): the regressors start at
/// w = 0, b = 0 and the intercept learns only at rate η_t while the 9N + 8 standardized features
/// together move the prediction ~(9N + 8)× faster; on raw targets the σ̂ model then stays biased
/// low for thousands of steps (on the synthetic flight of tests/learning: σ̂ ≈ 0.68 σ and 75 %
/// coverage at k = 3 after 6000 steps, against σ̂ ≈ 0.94 σ and 97 % with centring). The regressors
/// themselves remain exactly sklearn's.
///
/// Kinds (see BoundsKind): restrictive, or no learned dimension → WORST_CASE; a model re-learning after a failure →
/// WORST_CASE; fewer than min_training_samples fitted → WARMUP; fewer than N+1 states since the last
/// ResetHistory() → WORST_CASE (stale); otherwise LEARNED. The first trainable sample exists after
/// 2N+1 states, so LEARNED bounds appear after 2N + min_training_samples observations.
class DisturbanceLearningUnit {
 public:
  /// @param config validated here.
  /// @param A_d n×n, B_d n×3: the prediction model (dynamics::PredictionModel; n = 6, or 8 with the attitude
  ///        lag, whose states then join the features of eq. (16)); u_hover: its input offset. The bounds are on
  ///        the first 6 states [p; v] in either case.
  /// @throws std::invalid_argument if config.Validate() throws.
  /// @throws std::invalid_argument if A_d is not 6×6 or 8×8, B_d is not n×3, or any of A_d, B_d, u_hover
  ///         has a non-finite entry.
  DisturbanceLearningUnit(const DluConfig& config, const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                          const Eigen::Ref<const Eigen::MatrixXd>& B_d, const Input& u_hover);

  /// Records the state x_t with the input u_{t−1} applied since the previous observation, trains,
  /// and updates the bounds in force (see the class comment). On the first observation (or the first
  /// after ResetHistory()) u_applied is not used, but must still be finite.
  /// @param x the state in the prediction model's coordinates (n entries).
  /// @throws std::invalid_argument if x does not have n entries, or x or u_applied has a non-finite entry
  ///         (nothing is recorded and the models are untouched).
  /// @throws std::invalid_argument if an entry of x or u_applied exceeds config.max_abs_value in
  ///         magnitude, or the measured disturbance would be non-finite (likewise).
  void Observe(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied);

  /// The bounds for the next step from the current history: for w_t … w_{t+N−1} after
  /// Observe(x_t, ·). Before any observation: the envelope with kind WARMUP (WORST_CASE if
  /// restrictive).
  DisturbanceBounds PredictBounds() const { return bounds_; }

  /// The a-priori worst-case envelope as bounds of the given kind.
  DisturbanceBounds WorstCaseBounds(BoundsKind kind) const;

  /// Forgets the history (e.g. after a dropped state sample, so that no disturbance is measured
  /// across the gap); the models, the coverage and the counters are kept. Until N+1 new states
  /// are observed the bounds are WORST_CASE.
  void ResetHistory();

  /// Coverage so far: each measured w_t against the bounds that were in force for step t.
  const Coverage& coverage() const { return coverage_; }
  const DluStatistics& statistics() const { return statistics_; }
  const DluConfig& config() const { return config_; }
  const ExperienceLog& log() const { return log_; }

  /// kCalibrated: the outcome of the closed windows of learned dimension `dim` (updates, misses, k).
  /// @throws std::invalid_argument if dim is not a learned dimension.
  const AdaptiveConformalScale& validity_scale(int dim) const;

  /// The k currently used for learned dimension `dim` (config.k_sigma under BoundRule::kPaperK3).
  /// @throws std::invalid_argument if dim is not a learned dimension.
  double k_sigma(int dim) const;
  /// The μ̂ and σ̂ regressors and the feature standardizer of learned dimension `dim`.
  /// @throws std::invalid_argument if dim is not a learned dimension.
  const SgdRegressor& mean_model(int dim) const;
  const SgdRegressor& std_model(int dim) const;
  const OnlineStandardScaler& feature_scaler(int dim) const;

 private:
  struct DimensionModel {
    int dim;
    OnlineStandardScaler scaler;
    SgdRegressor mean_model;
    SgdRegressor std_model;
    KSigmaCalibrator calibrator;
    AdaptiveConformalScale validity_scale;
    double mean_target_mean = 0.0;     // running means of the μ̂ and σ̂ targets
    double std_target_mean = 0.0;
    std::int64_t samples_trained = 0;  // since construction or the last failure
    bool recovering = false;           // failed, and not yet re-trained on min_training_samples
  };

  const DimensionModel& Model(int dim) const;
  AdaptiveConformalScale MakeValidityScale() const;
  double ScaleOf(const DimensionModel& model) const;
  void ScoreClosedWindows(const State& w);
  void Train();
  void FailModel(DimensionModel* model);
  DisturbanceBounds ComputeBounds();

  DluConfig config_;
  ExperienceLog log_;
  std::vector<DimensionModel> models_;
  DisturbanceBounds bounds_;
  Coverage coverage_;
  WindowValidityTracker box_windows_;  // kCalibrated: the open windows of the LEARNED boxes
  DluStatistics statistics_;
  Eigen::VectorXd features_;
  Eigen::VectorXd standardized_;
};

}  // namespace skyshield::learning
