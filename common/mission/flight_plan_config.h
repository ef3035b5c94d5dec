#pragma once

#include <Eigen/Core>
#include <vector>

// Configuration of the paper's flight plan through the canyon (paper §V-B, DESIGN §6).

namespace skyshield::mission {

/// The flight plan of paper §V-B: take off at (x₀, y₀) to the flight altitude, then advance the
/// goal along +y by coarse_step_m (0.10 m) until coarse_until_y_m (the canyon entrance, 1 m), then
/// by fine_step_m (0.05 m) until end_y_m (past the canyon), then land. A new goal is issued only
/// when the drone has been stabilized around the current one (position error < position_tolerance_m
/// and velocity error < velocity_tolerance_mps for the last stable_steps steps: the paper's 0.075
/// m, 0.1 m/s, 25 steps) and at most one goal per min_goal_dwell_s (the paper's 10 s).
///
/// Take-off and landing are smooth vertical ramps of the goal (as the Crazyflie's high-level
/// commander flies them), so that neither asks for a height change the LQR would answer with
/// saturated thrust or free fall.
struct FlightPlanConfig {
  /// Take-off position (x₀, y₀) in m; the paper's (0, 0).
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();
  /// Altitude of the traverse in m (> 0).
  double flight_altitude_m = 0.5;
  /// Peak speed of the take-off and landing ramps of the goal, m/s (> 0).
  double vertical_speed_mps = 0.25;
  /// Goal increment along y before coarse_until_y_m, m (> 0); the paper's 0.10 m.
  double coarse_step_m = 0.10;
  /// Where the fine increments begin, m (>= y₀); the paper's canyon entrance, 1 m.
  double coarse_until_y_m = 1.0;
  /// Goal increment along y from coarse_until_y_m on, m (> 0); the paper's 0.05 m.
  double fine_step_m = 0.05;
  /// Last traverse goal, m (> coarse_until_y_m): past the canyon's end.
  double end_y_m = 1.9;
  /// Altitude at which the landing ramp ends, m (>= 0, < flight_altitude_m): the height of the
  /// drone's centre when it rests on the floor.
  double landing_altitude_m = 0.03;
  /// Stabilization rule: ‖p − p_g‖₂ < position_tolerance_m and ‖v − v_g‖₂ < velocity_tolerance_mps
  /// for the last stable_steps consecutive steps.
  double position_tolerance_m = 0.075;
  double velocity_tolerance_mps = 0.1;
  int stable_steps = 25;
  /// At most one new goal per min_goal_dwell_s (>= 0), counted from the time a goal was issued.
  double min_goal_dwell_s = 10.0;
  /// A goal not stabilized within goal_timeout_s of being issued ends the plan as timed out
  /// (> min_goal_dwell_s).
  double goal_timeout_s = 60.0;

  /// Largest number of traverse goals a configuration may produce (guards against a tiny step).
  static constexpr int kMaxTraverseGoals = 10000;

  /// @throws std::invalid_argument if any number is non-finite.
  /// @throws std::invalid_argument if flight_altitude_m <= 0 or vertical_speed_mps <= 0.
  /// @throws std::invalid_argument if coarse_step_m <= 0 or fine_step_m <= 0.
  /// @throws std::invalid_argument if coarse_until_y_m < start_xy_m.y() or end_y_m <=
  /// coarse_until_y_m.
  /// @throws std::invalid_argument if landing_altitude_m is not in [0, flight_altitude_m).
  /// @throws std::invalid_argument if position_tolerance_m <= 0 or velocity_tolerance_mps <= 0.
  /// @throws std::invalid_argument if stable_steps < 1.
  /// @throws std::invalid_argument if min_goal_dwell_s < 0 or goal_timeout_s <= min_goal_dwell_s.
  /// @throws std::invalid_argument if the plan would have more than kMaxTraverseGoals goals.
  void Validate() const;

  /// The y of the traverse goals in order: y₀ + k·coarse_step_m while below coarse_until_y_m, then
  /// coarse_until_y_m itself, then coarse_until_y_m + j·fine_step_m while below end_y_m, then
  /// end_y_m (a shorter last step where a range is not a whole number of steps; a value within 1e-9
  /// m of a range end is that end). For the defaults: 0.1, 0.2, …, 1.0, 1.05, 1.10, …, 1.9 (28
  /// goals).
  /// @throws std::invalid_argument if the config is invalid (Validate).
  std::vector<double> TraverseGoalsY() const;
};

}  // namespace skyshield::mission
