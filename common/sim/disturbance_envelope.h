#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dynamics/quadrotor_params.h"

// The a-priori worst-case per-step disturbance envelope of the restrictive mode (paper §VI, DESIGN
// §4 and §6): derived from the disturbance w_t measured over calibration flights, with a margin,
// and checked against the w_t of other flights.

namespace skyshield::sim {

/// A box [lower, upper] ⊂ R⁶ for the per-step disturbance w_t (m and m/s per step).
struct DisturbanceEnvelope {
  dynamics::State lower = dynamics::State::Zero();
  dynamics::State upper = dynamics::State::Zero();

  /// lower_i <= w_i <= upper_i for every i.
  bool Contains(const dynamics::State& w) const;
  /// @throws std::invalid_argument if an entry is non-finite or lower_i > upper_i.
  void Validate() const;
};

/// The symmetric envelope ±margin · max_t |w_t,i| per dimension i over the samples (DESIGN §6:
/// "derive it from measured w_t over flights with margin"). Symmetric because a controller flying
/// differently from the calibration flights (e.g. the learning controller) meets the field from
/// other sides.
/// @param samples measured w_t, at least one.
/// @param margin factor >= 1.
/// @throws std::invalid_argument if samples is empty or has a non-finite entry, or margin is not
///         finite and >= 1.
DisturbanceEnvelope EnvelopeFromSamples(const std::vector<dynamics::State>& samples, double margin);

/// How often a flight's measured w_t left an envelope.
class EnvelopeCheck {
 public:
  EnvelopeCheck() { outside_per_dimension_.fill(0); }
  /// Counts w against the envelope.
  void Add(const DisturbanceEnvelope& envelope, const dynamics::State& w);
  /// Adds another check's counts.
  void Merge(const EnvelopeCheck& other);

  std::int64_t steps() const { return steps_; }
  /// Steps with some component outside.
  std::int64_t outside_steps() const { return outside_steps_; }
  const std::array<std::int64_t, 6>& outside_per_dimension() const {
    return outside_per_dimension_;
  }
  /// outside_steps / steps (0 without steps).
  double OutsideFraction() const;
  /// Per dimension, steps outside / steps.
  std::array<double, 6> OutsideFractionPerDimension() const;
  /// The largest |w_i| / envelope half-width seen per dimension (how close to the edge; > 1
  /// outside), measured from the envelope's midpoint.
  const std::array<double, 6>& largest_ratio() const { return largest_ratio_; }

 private:
  std::int64_t steps_ = 0;
  std::int64_t outside_steps_ = 0;
  std::array<std::int64_t, 6> outside_per_dimension_;
  std::array<double, 6> largest_ratio_{};
};

}  // namespace skyshield::sim
