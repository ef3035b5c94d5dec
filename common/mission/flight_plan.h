#pragma once

#include <Eigen/Core>
#include <vector>

#include "dynamics/quadrotor_params.h"
#include "mission/flight_plan_config.h"

// The flight plan of paper §V-B as a state machine fed with the measured state once per control
// step (DESIGN §6). Used by the in-process flight (sim/closed_loop_flight.h) and the mission
// service.

namespace skyshield::mission {

enum class FlightPhase {
  kTakeoff,   ///< goal ramps up from the first measured altitude to the flight altitude
  kTraverse,  ///< goals along +y (coarse, then fine steps)
  kLanding,   ///< goal ramps down to the landing altitude at the last traverse goal's (x, y)
  kFinished,  ///< stabilized at the landing altitude: the plan is complete
  kTimedOut,  ///< a goal was not stabilized within goal_timeout_s: the plan is abandoned
};

/// "takeoff", "traverse", "landing", "finished" or "timed_out".
const char* FlightPhaseName(FlightPhase phase);

/// The goal for one control step.
struct PlanStep {
  /// Goal state g = [p_g; v_g] (m, m/s); v_g is the ramp's vertical speed while a ramp moves.
  dynamics::State goal = dynamics::State::Zero();
  /// 0 for the take-off, 1 … n for the traverse goals, n + 1 for the landing.
  int plan_index = 0;
  FlightPhase phase = FlightPhase::kTakeoff;
  /// True on the step a new plan index was issued.
  bool goal_changed = false;
};

/// Paper §V-B: "the goal updates are given every 10 seconds with the additional restriction that
/// the drone has to first stabilize well enough around the desired state before the next goal
/// position is sent … the position and velocity errors [must] be less than 0.075 m and 0.1 m/s
/// respectively for the last 25 time steps".
///
/// Rule, evaluated on each Update(t, x̂) with the measured state x̂ at time t against the current
/// goal g(t):
///   stable ← stable + 1 if ‖p̂ − p_g‖₂ < tol_p and ‖v̂ − v_g‖₂ < tol_v, else 0;
///   the goal advances iff its ramp (if any) has ended, stable ≥ stable_steps and
///   t − t_issued ≥ min_goal_dwell_s (within 1e-9 s); the new goal is returned for this very step,
///   with t_issued ← t and stable ← 0. The landing goal, once stable for stable_steps steps,
///   finishes the plan (no dwell: no new goal is sent). A goal still not advanced at t − t_issued >
///   goal_timeout_s times out.
/// Take-off ramps from the altitude measured at the first Update, landing from the flight altitude,
/// along a smoothstep z(s) = z₀ + Δ (3s² − 2s³), s = (t − t_issued)/T ∈ [0, 1], whose speed
/// v_z = 6Δ s(1 − s)/T starts and ends at 0 and peaks at vertical_speed_mps (T = 1.5 |Δ| /
/// vertical_speed_mps): the goal's position and velocity are continuous, so the LQR's command is.
/// Stable steps are counted only once the ramp has ended.
class FlightPlan {
 public:
  /// @throws std::invalid_argument if config is invalid (FlightPlanConfig::Validate).
  explicit FlightPlan(const FlightPlanConfig& config);

  /// One control step. Once finished or timed out, returns the last goal unchanged.
  /// @param time_s time of the measurement in s, non-decreasing between calls.
  /// @param measured measured state x̂ (m, m/s).
  /// @throws std::invalid_argument if time_s or measured is non-finite, or time_s decreases.
  PlanStep Update(double time_s, const dynamics::State& measured);

  /// The traverse waypoints (x₀, y_k, altitude), in order (FlightPlanConfig::TraverseGoalsY).
  const std::vector<Eigen::Vector3d>& traverse_waypoints() const { return waypoints_; }
  /// Number of plan indices: take-off + traverse goals + landing.
  int plan_length() const { return static_cast<int>(waypoints_.size()) + 2; }
  /// The last step's answer (the take-off goal at the start altitude before the first Update).
  const PlanStep& current() const { return current_; }
  bool finished() const { return current_.phase == FlightPhase::kFinished; }
  bool timed_out() const { return current_.phase == FlightPhase::kTimedOut; }
  /// Consecutive stable steps around the current goal.
  int stable_count() const { return stable_count_; }
  /// Time the current goal was issued, s.
  double goal_issued_time_s() const { return issued_time_s_; }
  const FlightPlanConfig& config() const { return config_; }

 private:
  // Goal state at time t for the current plan index; sets *ramp_done.
  dynamics::State GoalAt(double time_s, bool* ramp_done) const;
  void Issue(int plan_index, double time_s);

  FlightPlanConfig config_;
  std::vector<Eigen::Vector3d> waypoints_;
  PlanStep current_;
  bool started_ = false;
  double last_time_s_ = 0.0;
  double issued_time_s_ = 0.0;
  double ramp_from_z_m_ = 0.0;
  int stable_count_ = 0;
};

}  // namespace skyshield::mission
