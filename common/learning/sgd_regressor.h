#pragma once

#include <cstdint>
#include <stdexcept>

#include <Eigen/Core>

// Linear regression by plain stochastic gradient descent with scikit-learn's SGDRegressor semantics
// (sklearn.linear_model.SGDRegressor, checked against scikit-learn 1.2.1): squared loss, L2 penalty,
// the "invscaling" learning rate, partial_fit one sample at a time, average=False.
// Used by the disturbance learning unit (paper §IV-C) for the score function f(S_I) = wᵀ S_I + b.

namespace skyshield::learning {

/// Hyper-parameters, named as in sklearn's SGDRegressor.
struct SgdRegressorConfig {
  /// L2 penalty strength α (sklearn `alpha`); the objective is ½(y − f(x))² + α/2 ‖w‖².
  double alpha = 1e-4;
  /// Initial learning rate η₀ (sklearn `eta0`).
  double eta0 = 0.01;
  /// Exponent of the inverse scaling learning rate (sklearn `power_t`).
  double power_t = 0.25;
  /// Learn the intercept b (sklearn `fit_intercept`).
  bool fit_intercept = true;

  /// @throws std::invalid_argument if alpha is negative or non-finite.
  /// @throws std::invalid_argument if eta0 is not positive or non-finite.
  /// @throws std::invalid_argument if power_t is negative or non-finite.
  void Validate() const;
};

/// Thrown by SgdRegressor::PartialFit when an update would make the coefficients non-finite
/// (sklearn raises ValueError "Floating-point under-/overflow occurred"). The regressor keeps the
/// coefficients it had before that sample.
class SgdDivergedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Single-output SGD regressor.
///
/// Update rule for one sample (x, y) at sklearn's step counter t (t = 1 for the first sample ever,
/// +1 per sample; sklearn's `t_`), exactly the order of sklearn's `_plain_sgd`:
///
///     η_t  = η₀ / t^power_t                         (learning_rate="invscaling")
///     p    = wᵀ x + b                               (prediction with the old weights)
///     g    = clip(p − y, −1e12, 1e12)               (squared-loss derivative, sklearn's MAX_DLOSS)
///     w   ← max(0, 1 − η_t α) · w                   (L2 penalty, applied before the gradient step)
///     w   ← w − η_t g x
///     b   ← b − η_t g                               (no penalty on b; intercept_decay = 1 for dense x)
///
/// Deliberate difference: sklearn stores w as (scale, vector) ("wscale trick") to make the L2 shrink
/// O(1) for sparse data; here w is scaled in place. The two differ only by floating-point rounding
/// (largest scaled difference 1.4e-14 on the golden streams of tests/golden/learning).
class SgdRegressor {
 public:
  /// @param n_features length of x (> 0).
  /// @throws std::invalid_argument if n_features <= 0.
  /// @throws std::invalid_argument if config.Validate() throws.
  SgdRegressor(int n_features, const SgdRegressorConfig& config);

  /// η = η₀ / t^power_t, sklearn's invscaling schedule at step t (t >= 1).
  /// @throws std::invalid_argument if t < 1.
  static double InvscalingLearningRate(double eta0, double power_t, double t);

  /// The learning rate the next PartialFit sample will use.
  double NextLearningRate() const;

  /// One SGD step on one sample (sklearn `partial_fit` with a single row).
  /// @param x features, size n_features.
  /// @param y target.
  /// @throws std::invalid_argument if x has the wrong size.
  /// @throws std::invalid_argument if x or y is non-finite (the state is left unchanged).
  /// @throws SgdDivergedError if the update overflows (the state is left unchanged).
  void PartialFit(const Eigen::Ref<const Eigen::VectorXd>& x, double y);

  /// sklearn `partial_fit` on several rows with shuffle=False: one step per row, in row order.
  /// @param X n_samples × n_features.
  /// @param y n_samples targets.
  /// @throws std::invalid_argument if X has the wrong number of columns or y the wrong size.
  /// @throws std::invalid_argument if any value is non-finite (nothing is fitted).
  /// @throws SgdDivergedError as for the single-sample overload (rows before it are kept).
  void PartialFit(const Eigen::Ref<const Eigen::MatrixXd>& X,
                  const Eigen::Ref<const Eigen::VectorXd>& y);

  /// f(x) = wᵀ x + b.
  /// @throws std::invalid_argument if x has the wrong size.
  double Predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// Back to w = 0, b = 0, t = 1.
  void Reset();

  int n_features() const { return static_cast<int>(coef_.size()); }
  const SgdRegressorConfig& config() const { return config_; }
  /// sklearn `coef_`.
  const Eigen::VectorXd& coef() const { return coef_; }
  /// sklearn `intercept_[0]`.
  double intercept() const { return intercept_; }
  /// sklearn `t_`: 1 + number of samples fitted.
  double t() const { return t_; }
  std::int64_t samples_seen() const { return samples_seen_; }

 private:
  SgdRegressorConfig config_;
  Eigen::VectorXd coef_;
  double intercept_ = 0.0;
  double t_ = 1.0;
  std::int64_t samples_seen_ = 0;
};

}  // namespace skyshield::learning
