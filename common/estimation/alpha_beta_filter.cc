#include "estimation/alpha_beta_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::estimation {

AlphaBetaGains AlphaBetaGainsFromTrackingIndex(double process_accel_std_mps2,
                                               double measurement_std_m, double period_s) {
  for (double v : {process_accel_std_mps2, measurement_std_m, period_s}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "AlphaBetaGainsFromTrackingIndex: every argument must be finite and > 0, got " +
          std::to_string(v));
    }
  }
  const double lambda = process_accel_std_mps2 * period_s * period_s / measurement_std_m;
  const double root = std::sqrt(lambda * lambda + 8.0 * lambda);
  AlphaBetaGains gains;
  gains.alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * root) / 8.0;
  gains.beta = (lambda * lambda + 4.0 * lambda - lambda * root) / 4.0;
  return gains;
}

AlphaBetaFilter::AlphaBetaFilter(AlphaBetaGains gains, double period_s)
    : gains_(gains), period_s_(period_s) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw std::invalid_argument("AlphaBetaFilter: period_s must be finite and > 0, got " +
                                std::to_string(period_s));
  }
  if (!std::isfinite(gains.alpha) || gains.alpha <= 0.0 || gains.alpha >= 2.0) {
    throw std::invalid_argument("AlphaBetaFilter: alpha must be in (0, 2), got " +
                                std::to_string(gains.alpha));
  }
  if (!std::isfinite(gains.beta) || gains.beta <= 0.0 || gains.beta >= 4.0 - 2.0 * gains.alpha) {
    throw std::invalid_argument("AlphaBetaFilter: beta must be in (0, 4 - 2 alpha), got " +
                                std::to_string(gains.beta));
  }
}

void AlphaBetaFilter::Reset(const Eigen::Vector3d& z, const Eigen::Vector3d& v) {
  if (!z.allFinite() || !v.allFinite()) {
    throw std::invalid_argument("AlphaBetaFilter::Reset: non-finite position or velocity");
  }
  position_ = z;
  velocity_ = v;
}

void AlphaBetaFilter::Update(const Eigen::Vector3d& z) {
  if (!z.allFinite()) {
    throw std::invalid_argument("AlphaBetaFilter::Update: the measurement has a non-finite entry");
  }
  const Eigen::Vector3d predicted = position_ + period_s_ * velocity_;
  const Eigen::Vector3d residual = z - predicted;
  position_ = predicted + gains_.alpha * residual;
  velocity_ += (gains_.beta / period_s_) * residual;
}

}  // namespace skyshield::estimation
