#include "util/latency_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::util {

LatencyStats::LatencyStats(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("LatencyStats: capacity must be > 0");
  values_.reserve(std::min<size_t>(capacity, 4096));
}

void LatencyStats::Add(double value) {
  ++total_;
  if (values_.size() < capacity_) {
    values_.push_back(value);
    return;
  }
  values_[next_] = value;
  next_ = (next_ + 1) % capacity_;
}

double LatencyStats::Percentile(double p) const { return NearestRankPercentile(values_, p); }

double LatencyStats::Max() const { return values_.empty() ? 0.0 : *std::max_element(values_.begin(), values_.end()); }

double NearestRankPercentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile must be in [0, 100], got " + std::to_string(p));
  if (values.empty()) return 0.0;
  // Nearest rank: r = ceil(p/100 · n), 1-based; p = 0 gives the minimum.
  const size_t n = values.size();
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::clamp<size_t>(rank, 1, n);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank - 1), values.end());
  return values[rank - 1];
}

}  // namespace skyshield::util
