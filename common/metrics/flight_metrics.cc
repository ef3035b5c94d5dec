#include "metrics/flight_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "util/latency_stats.h"

namespace skyshield::metrics {

FlightTimings CollectFlightTimings(const std::vector<loop::TimedSample>& samples) {
  FlightTimings t;
  std::map<uint64_t, int64_t> state_received;  // the first receipt of each state seq
  for (const loop::TimedSample& timed : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) {
      state_received.emplace(s->seq, timed.receive_time_ns);
    } else if (const auto* c = std::get_if<loop::CommandSample>(&timed.sample)) {
      t.verify_time_us.push_back(c->verify_time_us);
      const auto it = state_received.find(c->state_seq);
      if (it != state_received.end() && timed.receive_time_ns > 0 && it->second > 0) {
        t.loop_latency_ms.push_back(static_cast<double>(timed.receive_time_ns - it->second) / 1e6);
      }
    } else if (const auto* h = std::get_if<loop::HealthSample>(&timed.sample)) {
      if (h->report.service == "drone_gateway") {
        t.gateway_round_trip_ms_p50 = h->report.latency_us_p50 / 1e3;
        t.gateway_round_trip_ms_p99 = h->report.latency_us_p99 / 1e3;
      }
    }
  }
  return t;
}

FlightMetrics ComputeFlightMetrics(const std::vector<loop::TimedSample>& samples, int plan_length, FlightTimings* timings_out) {
  FlightMetrics m;
  m.min_clearance_m = std::numeric_limits<double>::infinity();
  std::map<uint64_t, loop::GoalSample> goals;
  std::map<uint64_t, Eigen::Vector3d> true_position;
  bool plan_complete = false;
  uint64_t last_state_seq = 0;
  for (const loop::TimedSample& timed : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) last_state_seq = std::max(last_state_seq, s->seq);
  }
  for (const loop::TimedSample& timed : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) {
      ++m.steps;
      m.duration_s = std::max(m.duration_s, s->sim_time_s);
      m.failsafe_steps += s->applied_source == loop::CommandSource::kFailsafe;
    } else if (const auto* g = std::get_if<loop::GoalSample>(&timed.sample)) {
      goals[g->seq] = *g;
      plan_complete = plan_complete || g->plan_complete;
    } else if (const auto* c = std::get_if<loop::CommandSample>(&timed.sample)) {
      // The command for the last state is never applied (the gateway has stopped) and whether it was
      // recorded at all depends on timing: only commands that a later state followed count.
      if (c->state_seq >= last_state_seq) continue;
      ++m.commands;
      m.safe += c->safe;
      m.replaced += c->source == loop::CommandSource::kBackup;
      m.learned_bounds += c->bounds_kind == loop::BoundsKind::kLearned;
    } else if (const auto* t = std::get_if<loop::TruthSample>(&timed.sample)) {
      ++m.truth_samples;
      m.collided = m.collided || t->collided;
      m.min_clearance_m = std::min(m.min_clearance_m, t->min_clearance_m);
      true_position[t->state_seq] = t->true_position_m;
    }
  }
  if (!std::isfinite(m.min_clearance_m)) m.min_clearance_m = 0.0;
  m.completed = plan_complete && !m.collided;
  // Tracking: the goal in force at k is the newest with seq ≤ k.
  double squares = 0.0;
  uint64_t tracked = 0;
  for (const auto& [seq, p] : true_position) {
    const auto it = goals.upper_bound(seq);
    if (it == goals.begin()) continue;
    const loop::GoalSample& goal = std::prev(it)->second;
    if (goal.plan_index < 1 || static_cast<int>(goal.plan_index) > plan_length - 2) continue;
    squares += (p - goal.goal.head<3>()).squaredNorm();
    ++tracked;
  }
  m.tracking_error_m = tracked > 0 ? std::sqrt(squares / static_cast<double>(tracked)) : 0.0;
  m.tracked_steps = tracked;
  FlightTimings timings = CollectFlightTimings(samples);
  m.verify_time_us_p50 = util::NearestRankPercentile(timings.verify_time_us, 50);
  m.verify_time_us_p99 = util::NearestRankPercentile(timings.verify_time_us, 99);
  m.loop_latency_ms_p50 = util::NearestRankPercentile(timings.loop_latency_ms, 50);
  m.loop_latency_ms_p99 = util::NearestRankPercentile(timings.loop_latency_ms, 99);
  m.gateway_round_trip_ms_p50 = timings.gateway_round_trip_ms_p50;
  m.gateway_round_trip_ms_p99 = timings.gateway_round_trip_ms_p99;
  if (timings_out != nullptr) *timings_out = std::move(timings);
  return m;
}

}  // namespace skyshield::metrics
