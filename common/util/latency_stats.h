#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace skyshield::util {

/// Percentiles over the most recent `capacity` values (a ring buffer), for latency figures in `health` and in
/// summaries. Percentile(p) uses the nearest-rank definition on the retained values: the smallest value v such
/// that at least p % of the values are ≤ v.
class LatencyStats {
 public:
  /// @throws std::invalid_argument if capacity is 0.
  explicit LatencyStats(size_t capacity = 4096);
  void Add(double value);
  size_t count() const { return values_.size(); }
  uint64_t total_count() const { return total_; }
  /// 0 when empty. @throws std::invalid_argument if p is not in [0, 100].
  double Percentile(double p) const;
  double Max() const;

 private:
  size_t capacity_;
  size_t next_ = 0;
  uint64_t total_ = 0;
  std::vector<double> values_;
};

/// Nearest-rank percentile of a sample (copied and partially sorted). 0 when empty.
/// @throws std::invalid_argument if p is not in [0, 100].
double NearestRankPercentile(std::vector<double> values, double p);

}  // namespace skyshield::util
