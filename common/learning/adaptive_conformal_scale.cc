#include "learning/adaptive_conformal_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "util/number_text.h"

namespace skyshield::learning {

AdaptiveConformalScale::AdaptiveConformalScale(double alpha, double gamma, double k_initial, double k_min, double k_max)
    : alpha_(alpha), gamma_(gamma), k_min_(k_min), k_max_(k_max), k_(k_initial) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("AdaptiveConformalScale: alpha must be in (0, 1), got " + util::ExactNumberText(alpha));
  }
  if (!std::isfinite(gamma) || gamma <= 0.0) {
    throw std::invalid_argument("AdaptiveConformalScale: gamma must be finite and > 0, got " + util::ExactNumberText(gamma));
  }
  if (!std::isfinite(k_min) || !std::isfinite(k_max) || k_min <= 0.0 || k_max < k_min) {
    throw std::invalid_argument("AdaptiveConformalScale: need 0 < k_min <= k_max, got k_min = " + util::ExactNumberText(k_min) +
                                ", k_max = " + util::ExactNumberText(k_max));
  }
  if (!std::isfinite(k_initial)) {
    throw std::invalid_argument("AdaptiveConformalScale: k_initial must be finite, got " + util::ExactNumberText(k_initial));
  }
  k_ = std::clamp(k_initial, k_min_, k_max_);
}

void AdaptiveConformalScale::Update(bool miss) {
  const double err = miss ? 1.0 : 0.0;
  // k_{t+1} = k_t + γ (miss_t − α), kept in [k_min, k_max].
  k_ = std::clamp(k_ + gamma_ * (err - alpha_), k_min_, k_max_);
  ++updates_;
  misses_ += miss ? 1 : 0;
}

double AdaptiveConformalScale::MissRate() const {
  if (updates_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(misses_) / static_cast<double>(updates_);
}

}  // namespace skyshield::learning
