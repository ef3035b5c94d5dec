#pragma once

#include <array>
#include <cstdint>

#include "learning/dlu_config.h"
#include "learning/learning_types.h"

// Coverage of the disturbance bounds (DESIGN §4): the share of measured w_t that fell inside the
// bounds that were in force for step t.

namespace skyshield::learning {

/// Counts of steps and of steps whose disturbance was inside, overall (all six components at once)
/// and per component.
struct CoverageCounts {
  std::int64_t steps = 0;
  std::int64_t inside_all = 0;
  std::array<std::int64_t, kStateSize> inside{};

  /// inside_all / steps; NaN if steps == 0.
  double Share() const;
  /// inside[dim] / steps; NaN if steps == 0.
  /// @throws std::invalid_argument if dim is not in [0, 6).
  double Share(int dim) const;
  /// Counts one step: w against [lower, upper].
  void Add(const State& w, const State& lower, const State& upper);
  /// Adds another sequence's counts (pooling flights).
  void Merge(const CoverageCounts& other);
};

/// Coverage of one disturbance sequence.
struct Coverage {
  /// Against the bounds in force, whatever their kind.
  CoverageCounts in_force;
  /// Only the steps whose bounds in force were LEARNED.
  CoverageCounts learned;
  /// Against the a-priori worst-case envelope, every step (a miss here is a finding: the envelope
  /// is not a worst case; DESIGN §6).
  CoverageCounts worst_case;
};

}  // namespace skyshield::learning
