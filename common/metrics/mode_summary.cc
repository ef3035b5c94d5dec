#include "metrics/mode_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "util/latency_stats.h"

namespace skyshield::metrics {

ModeSummary SummarizeMode(config::ShieldMode mode, const std::vector<const FlightAnalysis*>& flights, const XyRegion& region,
                          learning::BoundRule bound_rule) {
  if (flights.empty()) throw std::invalid_argument(std::string("SummarizeMode: no flights for mode '") + config::ShieldModeName(mode) + "'");
  ModeSummary s;
  s.mode = mode;
  if (config::IsLearnedMode(mode)) s.bound_rule = bound_rule;
  s.min_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<double> verify, latency;
  int64_t safe = 0;
  double tracking = 0.0;
  int tracking_flights = 0;
  for (const FlightAnalysis* f : flights) {
    if (f->run.mode != mode) {
      throw std::invalid_argument("SummarizeMode: flight " + std::to_string(f->run.index) + " is of mode '" +
                                  config::ShieldModeName(f->run.mode) + "', not '" + config::ShieldModeName(mode) + "'");
    }
    s.seeds.push_back(f->run.seed);
    ++s.flights;
    s.completed += f->metrics.completed ? 1 : 0;
    s.collisions += f->metrics.collided ? 1 : 0;
    s.grid.Merge(f->grid);
    for (const auto& [index, cell] : f->grid.cells()) {
      safe += cell.safe;
      s.verdicts += cell.total;
    }
    s.training_steps += f->training_steps;
    s.skipped_training_steps += f->skipped_training_steps;
    s.coverage.Merge(f->coverage);
    s.learned_coverage.Merge(f->learned_coverage);
    s.worst_case_coverage.Merge(f->worst_case_coverage);
    s.estimate.Merge(f->estimate);
    s.validity.Merge(f->validity);
    s.learned_box_validity.Merge(f->learned_box_validity);
    if (f->metrics.tracked_steps > 0) {
      tracking += f->metrics.tracking_error_m;
      ++tracking_flights;
    }
    if (f->metrics.truth_samples > 0) s.min_clearance_m = std::min(s.min_clearance_m, f->metrics.min_clearance_m);
    verify.insert(verify.end(), f->verify_time_us.begin(), f->verify_time_us.end());
    latency.insert(latency.end(), f->loop_latency_ms.begin(), f->loop_latency_ms.end());
  }
  s.canyon = s.grid.InRegion(region);
  s.safe_share = s.verdicts > 0 ? static_cast<double>(safe) / static_cast<double>(s.verdicts) : std::numeric_limits<double>::quiet_NaN();
  s.tracking_error_m = tracking_flights > 0 ? tracking / tracking_flights : std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(s.min_clearance_m)) s.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  s.verify_time_us_p50 = util::NearestRankPercentile(verify, 50);
  s.verify_time_us_p99 = util::NearestRankPercentile(verify, 99);
  s.loop_latency_ms_p50 = util::NearestRankPercentile(latency, 50);
  s.loop_latency_ms_p99 = util::NearestRankPercentile(latency, 99);
  return s;
}

}  // namespace skyshield::metrics
