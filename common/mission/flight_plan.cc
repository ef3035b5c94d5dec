#include "mission/flight_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::mission {
namespace {

// Times are sums of control periods: a dwell of 10 s after 500 steps of 0.02 s may come out as
// 9.999999999999998 s. Differences within this count as equal.
constexpr double kTimeTolS = 1e-9;

}  // namespace

const char* FlightPhaseName(FlightPhase phase) {
  switch (phase) {
    case FlightPhase::kTakeoff:
      return "takeoff";
    case FlightPhase::kTraverse:
      return "traverse";
    case FlightPhase::kLanding:
      return "landing";
    case FlightPhase::kFinished:
      return "finished";
    case FlightPhase::kTimedOut:
      return "timed_out";
  }
  return "unknown";
}

FlightPlan::FlightPlan(const FlightPlanConfig& config) : config_(config) {
  for (double y : config_.TraverseGoalsY()) {  // validates
    waypoints_.emplace_back(config_.start_xy_m.x(), y, config_.flight_altitude_m);
  }
  current_.goal.head<2>() = config_.start_xy_m;
  current_.goal(2) = config_.landing_altitude_m;
}

dynamics::State FlightPlan::GoalAt(double time_s, bool* ramp_done) const {
  dynamics::State g = dynamics::State::Zero();
  const int n = static_cast<int>(waypoints_.size());
  const int index = current_.plan_index;
  *ramp_done = true;
  if (index >= 1 && index <= n) {
    g.head<3>() = waypoints_[index - 1];
    return g;
  }
  // A vertical ramp: take-off (index 0) from the first measured altitude up, landing (n + 1) down.
  const bool takeoff = index == 0;
  const Eigen::Vector2d xy =
      takeoff ? config_.start_xy_m : Eigen::Vector2d(waypoints_.back().head<2>());
  const double target_z = takeoff ? config_.flight_altitude_m : config_.landing_altitude_m;
  const double distance = target_z - ramp_from_z_m_;
  // Smoothstep z = z₀ + Δ (3s² − 2s³), s = t/T, peak speed 1.5 |Δ|/T = vertical_speed_mps.
  const double duration_s = 1.5 * std::abs(distance) / config_.vertical_speed_mps;
  const double s = duration_s > 0.0 ? (time_s - issued_time_s_) / duration_s : 1.0;
  g.head<2>() = xy;
  if (s >= 1.0) {
    g(2) = target_z;
  } else {
    g(2) = ramp_from_z_m_ + distance * s * s * (3.0 - 2.0 * s);
    g(5) = distance * 6.0 * s * (1.0 - s) / duration_s;
    *ramp_done = false;
  }
  return g;
}

void FlightPlan::Issue(int plan_index, double time_s) {
  const int n = static_cast<int>(waypoints_.size());
  current_.plan_index = plan_index;
  current_.phase = plan_index == 0   ? FlightPhase::kTakeoff
                   : plan_index <= n ? FlightPhase::kTraverse
                                     : FlightPhase::kLanding;
  current_.goal_changed = true;
  issued_time_s_ = time_s;
  stable_count_ = 0;
  if (plan_index == n + 1) ramp_from_z_m_ = config_.flight_altitude_m;
}

PlanStep FlightPlan::Update(double time_s, const dynamics::State& measured) {
  if (!std::isfinite(time_s)) {
    throw std::invalid_argument("FlightPlan::Update: time_s must be finite, got " +
                                std::to_string(time_s));
  }
  if (!measured.allFinite()) {
    throw std::invalid_argument("FlightPlan::Update: the measured state has a non-finite entry");
  }
  if (started_ && time_s < last_time_s_) {
    throw std::invalid_argument("FlightPlan::Update: time_s went back from " +
                                std::to_string(last_time_s_) + " to " + std::to_string(time_s));
  }
  last_time_s_ = time_s;
  current_.goal_changed = false;
  if (finished() || timed_out()) return current_;
  if (!started_) {
    started_ = true;
    ramp_from_z_m_ = measured(2);
    Issue(0, time_s);
  }

  bool ramp_done = true;
  current_.goal = GoalAt(time_s, &ramp_done);
  const bool within =
      (measured.head<3>() - current_.goal.head<3>()).norm() < config_.position_tolerance_m &&
      (measured.tail<3>() - current_.goal.tail<3>()).norm() < config_.velocity_tolerance_mps;
  stable_count_ = ramp_done && within ? stable_count_ + 1 : 0;

  const int last_index = plan_length() - 1;
  const bool stabilized = ramp_done && stable_count_ >= config_.stable_steps;
  if (stabilized && current_.plan_index == last_index) {
    current_.phase = FlightPhase::kFinished;
    return current_;
  }
  if (stabilized && time_s - issued_time_s_ >= config_.min_goal_dwell_s - kTimeTolS) {
    Issue(current_.plan_index + 1, time_s);
    current_.goal = GoalAt(time_s, &ramp_done);
    return current_;
  }
  if (time_s - issued_time_s_ > config_.goal_timeout_s) {
    current_.phase = FlightPhase::kTimedOut;
  }
  return current_;
}

}  // namespace skyshield::mission
