#include "sim/disturbance_envelope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::sim {

bool DisturbanceEnvelope::Contains(const dynamics::State& w) const {
  return (w.array() >= lower.array()).all() && (w.array() <= upper.array()).all();
}

void DisturbanceEnvelope::Validate() const {
  if (!lower.allFinite() || !upper.allFinite()) {
    throw std::invalid_argument("DisturbanceEnvelope: non-finite bound");
  }
  for (int i = 0; i < dynamics::kStateSize; ++i) {
    if (lower(i) > upper(i)) {
      throw std::invalid_argument("DisturbanceEnvelope: lower[" + std::to_string(i) +
                                  "] = " + std::to_string(lower(i)) +
                                  " exceeds upper = " + std::to_string(upper(i)));
    }
  }
}

DisturbanceEnvelope EnvelopeFromSamples(const std::vector<dynamics::State>& samples,
                                        double margin) {
  if (samples.empty()) {
    throw std::invalid_argument("EnvelopeFromSamples: no samples");
  }
  if (!std::isfinite(margin) || margin < 1.0) {
    throw std::invalid_argument("EnvelopeFromSamples: margin must be finite and >= 1, got " +
                                std::to_string(margin));
  }
  dynamics::State largest = dynamics::State::Zero();
  for (const auto& w : samples) {
    if (!w.allFinite()) throw std::invalid_argument("EnvelopeFromSamples: non-finite sample");
    largest = largest.cwiseMax(w.cwiseAbs());
  }
  DisturbanceEnvelope e;
  e.upper = margin * largest;
  e.lower = -e.upper;
  return e;
}

void EnvelopeCheck::Add(const DisturbanceEnvelope& envelope, const dynamics::State& w) {
  ++steps_;
  bool outside = false;
  for (int i = 0; i < dynamics::kStateSize; ++i) {
    const bool out = !(w(i) >= envelope.lower(i) && w(i) <= envelope.upper(i));
    if (out) {
      ++outside_per_dimension_[i];
      outside = true;
    }
    const double half_width = 0.5 * (envelope.upper(i) - envelope.lower(i));
    const double offset = std::abs(w(i) - 0.5 * (envelope.upper(i) + envelope.lower(i)));
    const double ratio = half_width > 0.0
                             ? offset / half_width
                             : (offset > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    largest_ratio_[i] = std::max(largest_ratio_[i], ratio);
  }
  if (outside) ++outside_steps_;
}

void EnvelopeCheck::Merge(const EnvelopeCheck& other) {
  steps_ += other.steps_;
  outside_steps_ += other.outside_steps_;
  for (int i = 0; i < dynamics::kStateSize; ++i) {
    outside_per_dimension_[i] += other.outside_per_dimension_[i];
    largest_ratio_[i] = std::max(largest_ratio_[i], other.largest_ratio_[i]);
  }
}

double EnvelopeCheck::OutsideFraction() const {
  return steps_ == 0 ? 0.0 : static_cast<double>(outside_steps_) / static_cast<double>(steps_);
}

std::array<double, 6> EnvelopeCheck::OutsideFractionPerDimension() const {
  std::array<double, 6> f{};
  for (int i = 0; i < dynamics::kStateSize; ++i) {
    f[i] = steps_ == 0
               ? 0.0
               : static_cast<double>(outside_per_dimension_[i]) / static_cast<double>(steps_);
  }
  return f;
}

}  // namespace skyshield::sim
