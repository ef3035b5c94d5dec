#include "learning/sgd_regressor.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "util/number_text.h"

namespace skyshield::learning {
namespace {

// sklearn _sgd_fast.pyx: MAX_DLOSS, the clip on the loss derivative.
constexpr double kMaxDloss = 1e12;

}  // namespace

void SgdRegressorConfig::Validate() const {
  if (!std::isfinite(alpha) || alpha < 0.0) {
    throw std::invalid_argument("SgdRegressorConfig: alpha must be finite and >= 0, got " + util::ExactNumberText(alpha));
  }
  if (!std::isfinite(eta0) || eta0 <= 0.0) {
    throw std::invalid_argument("SgdRegressorConfig: eta0 must be finite and > 0, got " + util::ExactNumberText(eta0));
  }
  if (!std::isfinite(power_t) || power_t < 0.0) {
    throw std::invalid_argument("SgdRegressorConfig: power_t must be finite and >= 0, got " +
                                util::ExactNumberText(power_t));
  }
}

SgdRegressor::SgdRegressor(int n_features, const SgdRegressorConfig& config) : config_(config) {
  if (n_features <= 0) {
    throw std::invalid_argument("SgdRegressor: n_features must be > 0, got " +
                                std::to_string(n_features));
  }
  config_.Validate();
  coef_ = Eigen::VectorXd::Zero(n_features);
}

double SgdRegressor::InvscalingLearningRate(double eta0, double power_t, double t) {
  if (!(t >= 1.0)) {
    throw std::invalid_argument("SgdRegressor::InvscalingLearningRate: t must be >= 1, got " + util::ExactNumberText(t));
  }
  // sklearn: eta = eta0 / pow(t, power_t)
  return eta0 / std::pow(t, power_t);
}

double SgdRegressor::NextLearningRate() const {
  return InvscalingLearningRate(config_.eta0, config_.power_t, t_);
}

void SgdRegressor::PartialFit(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  if (x.size() != coef_.size()) {
    throw std::invalid_argument("SgdRegressor::PartialFit: x has " + std::to_string(x.size()) +
                                " features, expected " + std::to_string(coef_.size()));
  }
  if (!x.allFinite() || !std::isfinite(y)) {
    throw std::invalid_argument("SgdRegressor::PartialFit: non-finite sample (y = " + util::ExactNumberText(y) + ")");
  }
  const double eta = NextLearningRate();
  // p = wᵀx + b with the weights before this step.
  const double p = coef_.dot(x) + intercept_;
  // Squared loss ½(p − y)²: dloss = p − y, clipped as sklearn does.
  const double dloss = std::clamp(p - y, -kMaxDloss, kMaxDloss);
  const double update = -eta * dloss;
  // L2: w ← max(0, 1 − η α) w, then w ← w + update · x.
  const double shrink = std::max(0.0, 1.0 - eta * config_.alpha);
  Eigen::VectorXd next_coef = shrink * coef_;
  double next_intercept = intercept_;
  if (update != 0.0) {
    next_coef += update * x;
    if (config_.fit_intercept) {
      // b ← b + update · intercept_decay, intercept_decay = 1 for dense data.
      next_intercept += update;
    }
  }
  if (!next_coef.allFinite() || !std::isfinite(next_intercept)) {
    throw SgdDivergedError("SgdRegressor::PartialFit: floating-point overflow at step t = " +
                           util::ExactNumberText(t_) + " (learning rate " + util::ExactNumberText(eta) +
                           "); scale the features or lower eta0");
  }
  coef_.swap(next_coef);
  intercept_ = next_intercept;
  t_ += 1.0;
  ++samples_seen_;
}

void SgdRegressor::PartialFit(const Eigen::Ref<const Eigen::MatrixXd>& X,
                              const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (X.cols() != coef_.size()) {
    throw std::invalid_argument("SgdRegressor::PartialFit: X has " + std::to_string(X.cols()) +
                                " columns, expected " + std::to_string(coef_.size()));
  }
  if (y.size() != X.rows()) {
    throw std::invalid_argument("SgdRegressor::PartialFit: y has " + std::to_string(y.size()) +
                                " entries for " + std::to_string(X.rows()) + " rows");
  }
  if (!X.allFinite() || !y.allFinite()) {
    throw std::invalid_argument("SgdRegressor::PartialFit: non-finite value in X or y");
  }
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    PartialFit(X.row(i).transpose(), y(i));
  }
}

double SgdRegressor::Predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != coef_.size()) {
    throw std::invalid_argument("SgdRegressor::Predict: x has " + std::to_string(x.size()) +
                                " features, expected " + std::to_string(coef_.size()));
  }
  return coef_.dot(x) + intercept_;
}

void SgdRegressor::Reset() {
  coef_.setZero();
  intercept_ = 0.0;
  t_ = 1.0;
  samples_seen_ = 0;
}

}  // namespace skyshield::learning
