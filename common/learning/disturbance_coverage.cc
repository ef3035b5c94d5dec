#include "learning/disturbance_coverage.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::learning {

double CoverageCounts::Share() const {
  if (steps == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(inside_all) / static_cast<double>(steps);
}

double CoverageCounts::Share(int dim) const {
  if (dim < 0 || dim >= kStateSize) {
    throw std::invalid_argument("CoverageCounts::Share: dimension must be in [0, 6), got " +
                                std::to_string(dim));
  }
  if (steps == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(inside[dim]) / static_cast<double>(steps);
}

void CoverageCounts::Add(const State& w, const State& lower, const State& upper) {
  ++steps;
  bool all = true;
  for (int i = 0; i < kStateSize; ++i) {
    const bool in = w(i) >= lower(i) && w(i) <= upper(i);
    if (in) ++inside[i];
    all = all && in;
  }
  if (all) ++inside_all;
}

void CoverageCounts::Merge(const CoverageCounts& other) {
  steps += other.steps;
  inside_all += other.inside_all;
  for (int i = 0; i < kStateSize; ++i) inside[i] += other.inside[i];
}

}  // namespace skyshield::learning
