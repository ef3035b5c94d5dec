#pragma once

#include <vector>

#include "learning/dlu_config.h"

// Online calibration of k in [μ̂ − kσ̂, μ̂ + kσ̂] (beyond the paper; see KSigmaCalibrationConfig).

namespace skyshield::learning {

/// Sliding-window split-conformal choice of k for one disturbance component.
///
/// Each step with learned bounds contributes the score s_t = |w_t − μ̂_t| / σ̂_t (0 if w_t = μ̂_t,
/// +∞ if σ̂_t = 0 and w_t ≠ μ̂_t). With n scores in the window and r = ⌈target · (n + 1)⌉, k is the
/// r-th smallest score (k_max if r > n), clamped into [k_min, k_max]: at least `target` of the window's
/// scores are <= k, so the bounds μ̂ ± kσ̂ would have covered at least that share of the window.
class KSigmaCalibrator {
 public:
  /// @param fallback_k the k used until the window holds config.min_samples scores.
  /// @throws std::invalid_argument if config.Validate() throws or fallback_k is not finite and > 0.
  KSigmaCalibrator(const KSigmaCalibrationConfig& config, double fallback_k);

  /// Adds the outcome of one step with learned bounds (mean μ̂, std σ̂ >= 0) and updates k.
  /// @throws std::invalid_argument if any argument is non-finite or std < 0.
  void Record(double w, double mean, double std);

  /// The k to use for the next bounds.
  double k() const { return k_; }
  int window_size() const { return static_cast<int>(scores_.size()); }

 private:
  KSigmaCalibrationConfig config_;
  double fallback_k_;
  double k_;
  std::vector<double> scores_;  // ring buffer, at most config_.window entries
  int next_ = 0;
  std::vector<double> scratch_;
};

}  // namespace skyshield::learning
