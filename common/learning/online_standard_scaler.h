#pragma once

#include <cstdint>

#include <Eigen/Core>

// Online feature standardization with scikit-learn's StandardScaler semantics (partial_fit one
// sample at a time, then transform), used in front of the DLU's SGD regressors (DESIGN §4).

namespace skyshield::learning {

/// Running per-feature mean and population variance, z = (x − mean) / scale.
///
/// Update for one sample x after n samples (sklearn utils.extmath._incremental_mean_and_var, the
/// corrected two-pass formula of Chan, Golub & LeVeque 1983, reduced to one new sample):
///
///     mean' = (n·mean + x) / (n + 1)
///     var'  = (n·var + n/(n+1) · (n·mean/n − x)²) / (n + 1)
///
/// scale = sqrt(var), except 1 for features sklearn calls constant:
/// var <= n·ε·var + (n·mean·ε)², ε = machine epsilon (preprocessing._data._is_constant_feature).
/// Before any sample the transform is the identity (sklearn would refuse: not fitted).
class OnlineStandardScaler {
 public:
  /// @throws std::invalid_argument if n_features <= 0.
  explicit OnlineStandardScaler(int n_features);

  /// Adds one sample to the statistics (sklearn `partial_fit` with one row).
  /// @throws std::invalid_argument if x has the wrong size or a non-finite entry (state unchanged).
  void PartialFit(const Eigen::Ref<const Eigen::VectorXd>& x);

  /// z = (x − mean) / scale into *z (resized).
  /// @throws std::invalid_argument if x has the wrong size.
  void Transform(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* z) const;
  Eigen::VectorXd Transform(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  void Reset();

  int n_features() const { return static_cast<int>(mean_.size()); }
  /// sklearn `mean_`, `var_`, `scale_`, `n_samples_seen_`.
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& var() const { return var_; }
  const Eigen::VectorXd& scale() const { return scale_; }
  std::int64_t n_samples_seen() const { return n_; }

 private:
  Eigen::VectorXd mean_;
  Eigen::VectorXd var_;
  Eigen::VectorXd scale_;
  std::int64_t n_ = 0;
};

}  // namespace skyshield::learning
