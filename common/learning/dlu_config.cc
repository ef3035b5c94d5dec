#include "learning/dlu_config.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "util/number_text.h"

namespace skyshield::learning {

const char* BoundsKindName(BoundsKind kind) {
  switch (kind) {
    case BoundsKind::LEARNED:
      return "LEARNED";
    case BoundsKind::WORST_CASE:
      return "WORST_CASE";
    case BoundsKind::WARMUP:
      return "WARMUP";
  }
  return "UNKNOWN";
}

const char* BoundRuleName(BoundRule rule) {
  switch (rule) {
    case BoundRule::kPaperK3:
      return "PAPER_K3";
    case BoundRule::kWindowedCoverage:
      return "WINDOWED_COVERAGE";
    case BoundRule::kCalibrated:
      return "CALIBRATED";
  }
  return "UNKNOWN";
}

bool ParseBoundRule(const std::string& name, BoundRule* rule) {
  for (BoundRule r : {BoundRule::kPaperK3, BoundRule::kWindowedCoverage, BoundRule::kCalibrated}) {
    if (name == BoundRuleName(r)) {
      *rule = r;
      return true;
    }
  }
  return false;
}

void ValidityCalibrationConfig::Validate() const {
  if (!(target_validity > 0.0 && target_validity < 1.0)) {
    throw std::invalid_argument("ValidityCalibrationConfig: target_validity must be in (0, 1), got " +
                                util::ExactNumberText(target_validity));
  }
  if (!std::isfinite(gamma) || gamma <= 0.0) {
    throw std::invalid_argument("ValidityCalibrationConfig: gamma must be finite and > 0, got " +
                                util::ExactNumberText(gamma));
  }
  if (!std::isfinite(k_min) || !std::isfinite(k_max) || k_min <= 0.0 || k_max < k_min) {
    throw std::invalid_argument("ValidityCalibrationConfig: need 0 < k_min <= k_max, got k_min = " +
                                util::ExactNumberText(k_min) + ", k_max = " + util::ExactNumberText(k_max));
  }
}

double DluConfig::PerDimensionWindowMissTarget() const {
  const double dims = learned_dimensions.empty() ? 1.0 : static_cast<double>(learned_dimensions.size());
  return (1.0 - validity_calibration.target_validity) / dims;
}

bool DisturbanceBounds::Contains(const State& w) const {
  return (w.array() >= lower.array()).all() && (w.array() <= upper.array()).all();
}

void KSigmaCalibrationConfig::Validate() const {
  if (!(target_coverage > 0.0 && target_coverage < 1.0)) {
    throw std::invalid_argument("KSigmaCalibrationConfig: target_coverage must be in (0, 1), got " +
                                util::ExactNumberText(target_coverage));
  }
  if (window < 1) {
    throw std::invalid_argument("KSigmaCalibrationConfig: window must be >= 1, got " +
                                std::to_string(window));
  }
  if (min_samples < 1 || min_samples > window) {
    throw std::invalid_argument("KSigmaCalibrationConfig: min_samples must be in [1, window = " +
                                std::to_string(window) + "], got " + std::to_string(min_samples));
  }
  if (!std::isfinite(k_min) || !std::isfinite(k_max) || k_min <= 0.0 || k_max < k_min) {
    throw std::invalid_argument("KSigmaCalibrationConfig: need 0 < k_min <= k_max, got k_min = " +
                                util::ExactNumberText(k_min) + ", k_max = " + util::ExactNumberText(k_max));
  }
}

void DluConfig::Validate() const {
  if (horizon < 1) {
    throw std::invalid_argument("DluConfig: horizon must be >= 1, got " + std::to_string(horizon));
  }
  std::vector<bool> seen(kStateSize, false);
  for (int d : learned_dimensions) {
    if (d < 0 || d >= kStateSize) {
      throw std::invalid_argument("DluConfig: learned dimension must be in [0, 6), got " +
                                  std::to_string(d));
    }
    if (seen[d]) {
      throw std::invalid_argument("DluConfig: learned dimension " + std::to_string(d) +
                                  " listed twice");
    }
    seen[d] = true;
  }
  if (!std::isfinite(k_sigma) || k_sigma <= 0.0) {
    throw std::invalid_argument("DluConfig: k_sigma must be finite and > 0, got " + util::ExactNumberText(k_sigma));
  }
  for (int i = 0; i < kStateSize; ++i) {
    if (!std::isfinite(worst_case_lower(i)) || !std::isfinite(worst_case_upper(i)) ||
        worst_case_lower(i) > worst_case_upper(i)) {
      throw std::invalid_argument("DluConfig: worst-case envelope of " + std::string(kStateNames[i]) +
                                  " must be finite with lower <= upper, got [" +
                                  util::ExactNumberText(worst_case_lower(i)) + ", " + util::ExactNumberText(worst_case_upper(i)) + "]");
    }
  }
  if (min_training_samples < 1) {
    throw std::invalid_argument("DluConfig: min_training_samples must be >= 1, got " +
                                std::to_string(min_training_samples));
  }
  if (!std::isfinite(max_abs_value) || max_abs_value <= 0.0) {
    throw std::invalid_argument("DluConfig: max_abs_value must be finite and > 0, got " +
                                util::ExactNumberText(max_abs_value));
  }
  // In 64 bits: 2N + 1 overflows an int for a horizon above 2^30 (found by fuzz_dlu_config: {"horizon": 1188000000}).
  const int64_t needed_capacity = 2 * static_cast<int64_t>(horizon) + 1;
  if (static_cast<int64_t>(log_capacity) < needed_capacity) {
    throw std::invalid_argument("DluConfig: log_capacity must be >= 2 * horizon + 1 = " +
                                std::to_string(needed_capacity) + ", got " +
                                std::to_string(log_capacity));
  }
  sgd.Validate();
  calibration.Validate();
  validity_calibration.Validate();
}

}  // namespace skyshield::learning
