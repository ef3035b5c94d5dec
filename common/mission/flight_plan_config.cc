#include "mission/flight_plan_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::mission {
namespace {

// Range ends closer than this count as reached (decimal steps such as 0.1 are not exact in binary).
constexpr double kRangeTolM = 1e-9;

void RequireFinite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("FlightPlanConfig: ") + name + " must be finite, got " +
                                std::to_string(value));
  }
}

void RequirePositive(double value, const char* name) {
  if (!(value > 0.0)) {
    throw std::invalid_argument(std::string("FlightPlanConfig: ") + name + " must be > 0, got " +
                                std::to_string(value));
  }
}

// Appends from + k·step (k ≥ 1) while below to − tol, then `to`.
void AppendRange(double from, double to, double step, std::vector<double>* out) {
  for (int k = 1;; ++k) {
    const double y = from + k * step;
    if (y >= to - kRangeTolM) break;
    out->push_back(y);
    if (static_cast<int>(out->size()) > FlightPlanConfig::kMaxTraverseGoals) {
      throw std::invalid_argument("FlightPlanConfig: the plan has more than " +
                                  std::to_string(FlightPlanConfig::kMaxTraverseGoals) +
                                  " traverse goals (step too small)");
    }
  }
  out->push_back(to);
}

}  // namespace

void FlightPlanConfig::Validate() const {
  RequireFinite(start_xy_m.x(), "start_xy_m.x");
  RequireFinite(start_xy_m.y(), "start_xy_m.y");
  RequireFinite(flight_altitude_m, "flight_altitude_m");
  RequireFinite(vertical_speed_mps, "vertical_speed_mps");
  RequireFinite(coarse_step_m, "coarse_step_m");
  RequireFinite(coarse_until_y_m, "coarse_until_y_m");
  RequireFinite(fine_step_m, "fine_step_m");
  RequireFinite(end_y_m, "end_y_m");
  RequireFinite(landing_altitude_m, "landing_altitude_m");
  RequireFinite(position_tolerance_m, "position_tolerance_m");
  RequireFinite(velocity_tolerance_mps, "velocity_tolerance_mps");
  RequireFinite(min_goal_dwell_s, "min_goal_dwell_s");
  RequireFinite(goal_timeout_s, "goal_timeout_s");
  RequirePositive(flight_altitude_m, "flight_altitude_m");
  RequirePositive(vertical_speed_mps, "vertical_speed_mps");
  RequirePositive(coarse_step_m, "coarse_step_m");
  RequirePositive(fine_step_m, "fine_step_m");
  if (coarse_until_y_m < start_xy_m.y()) {
    throw std::invalid_argument("FlightPlanConfig: coarse_until_y_m must be >= the start y " +
                                std::to_string(start_xy_m.y()) + ", got " +
                                std::to_string(coarse_until_y_m));
  }
  if (end_y_m <= coarse_until_y_m) {
    throw std::invalid_argument("FlightPlanConfig: end_y_m must be > coarse_until_y_m = " +
                                std::to_string(coarse_until_y_m) + ", got " +
                                std::to_string(end_y_m));
  }
  if (landing_altitude_m < 0.0 || landing_altitude_m >= flight_altitude_m) {
    throw std::invalid_argument("FlightPlanConfig: landing_altitude_m must be in [0, " +
                                std::to_string(flight_altitude_m) + "), got " +
                                std::to_string(landing_altitude_m));
  }
  RequirePositive(position_tolerance_m, "position_tolerance_m");
  RequirePositive(velocity_tolerance_mps, "velocity_tolerance_mps");
  if (stable_steps < 1) {
    throw std::invalid_argument("FlightPlanConfig: stable_steps must be >= 1, got " +
                                std::to_string(stable_steps));
  }
  if (min_goal_dwell_s < 0.0) {
    throw std::invalid_argument("FlightPlanConfig: min_goal_dwell_s must be >= 0, got " +
                                std::to_string(min_goal_dwell_s));
  }
  if (goal_timeout_s <= min_goal_dwell_s) {
    throw std::invalid_argument("FlightPlanConfig: goal_timeout_s must be > min_goal_dwell_s = " +
                                std::to_string(min_goal_dwell_s) + ", got " +
                                std::to_string(goal_timeout_s));
  }
  // Builds the list once so that a too-small step is reported here.
  std::vector<double> ys;
  if (coarse_until_y_m > start_xy_m.y() + kRangeTolM) {
    AppendRange(start_xy_m.y(), coarse_until_y_m, coarse_step_m, &ys);
  }
  AppendRange(coarse_until_y_m, end_y_m, fine_step_m, &ys);
}

std::vector<double> FlightPlanConfig::TraverseGoalsY() const {
  Validate();
  std::vector<double> ys;
  if (coarse_until_y_m > start_xy_m.y() + kRangeTolM) {
    AppendRange(start_xy_m.y(), coarse_until_y_m, coarse_step_m, &ys);
  }
  AppendRange(coarse_until_y_m, end_y_m, fine_step_m, &ys);
  return ys;
}

}  // namespace skyshield::mission
