#include "learning/k_sigma_calibrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::learning {

KSigmaCalibrator::KSigmaCalibrator(const KSigmaCalibrationConfig& config, double fallback_k)
    : config_(config), fallback_k_(fallback_k), k_(fallback_k) {
  config_.Validate();
  if (!std::isfinite(fallback_k) || fallback_k <= 0.0) {
    throw std::invalid_argument("KSigmaCalibrator: fallback_k must be finite and > 0, got " +
                                std::to_string(fallback_k));
  }
  scores_.reserve(config_.window);
  scratch_.reserve(config_.window);
}

void KSigmaCalibrator::Record(double w, double mean, double std) {
  if (!std::isfinite(w) || !std::isfinite(mean) || !std::isfinite(std) || std < 0.0) {
    throw std::invalid_argument("KSigmaCalibrator::Record: need finite w, mean and std >= 0");
  }
  const double residual = std::abs(w - mean);
  double score;
  if (residual == 0.0) {
    score = 0.0;
  } else if (std == 0.0) {
    score = std::numeric_limits<double>::infinity();
  } else {
    score = residual / std;
  }
  if (static_cast<int>(scores_.size()) < config_.window) {
    scores_.push_back(score);
  } else {
    scores_[next_] = score;
    next_ = (next_ + 1) % config_.window;
  }
  const int n = static_cast<int>(scores_.size());
  if (n < config_.min_samples) {
    k_ = fallback_k_;
    return;
  }
  // r = ⌈target (n + 1)⌉, the conformal rank; k = r-th smallest score.
  const int r = static_cast<int>(std::ceil(config_.target_coverage * (n + 1)));
  double k = config_.k_max;
  if (r <= n) {
    scratch_.assign(scores_.begin(), scores_.end());
    std::nth_element(scratch_.begin(), scratch_.begin() + (r - 1), scratch_.end());
    k = scratch_[r - 1];
  }
  k_ = std::clamp(k, config_.k_min, config_.k_max);
}

}  // namespace skyshield::learning
