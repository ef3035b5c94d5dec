#include "mission/flight_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace skyshield::mission {
namespace {

constexpr double kDt = 0.02;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

dynamics::State At(const dynamics::State& goal) { return goal; }

dynamics::State Offset(const dynamics::State& goal, double dx_m, double dvx_mps = 0.0) {
  dynamics::State x = goal;
  x(0) += dx_m;
  x(3) += dvx_mps;
  return x;
}

// Feeds the goal itself as the measurement until the plan index changes or max_steps pass; returns
// the number of steps taken and leaves *t at the time of the change.
int StepsUntilChange(FlightPlan* plan, double* t, int max_steps = 100000) {
  const int index = plan->current().plan_index;
  for (int k = 0; k < max_steps; ++k) {
    *t += kDt;
    const PlanStep s = plan->Update(*t, At(plan->current().goal));
    if (s.plan_index != index || plan->finished()) return k + 1;
  }
  return -1;
}

TEST(FlightPlanConfigTest, DefaultsGiveThePapersGoalSequence) {
  // Paper §V-B: 10 cm steps until y = 1 m, then 5 cm steps; here to y = 1.9 m past the canyon.
  const std::vector<double> ys = FlightPlanConfig{}.TraverseGoalsY();
  std::vector<double> expected;
  for (int k = 1; k <= 10; ++k) expected.push_back(0.1 * k);
  for (int j = 1; j <= 18; ++j) expected.push_back(1.0 + 0.05 * j);
  ASSERT_EQ(ys.size(), expected.size());
  for (size_t i = 0; i < ys.size(); ++i) EXPECT_NEAR(ys[i], expected[i], 1e-12) << i;
  EXPECT_EQ(ys[9], 1.0);  // the range ends are exact
  EXPECT_EQ(ys.back(), 1.9);
}

TEST(FlightPlanConfigTest, ShorterLastStepWhenARangeIsNotWhole) {
  FlightPlanConfig c;
  c.coarse_step_m = 0.3;
  c.coarse_until_y_m = 1.0;
  c.fine_step_m = 0.25;
  c.end_y_m = 1.6;
  const std::vector<double> ys = c.TraverseGoalsY();
  const std::vector<double> expected = {0.3, 0.6, 0.9, 1.0, 1.25, 1.5, 1.6};
  ASSERT_EQ(ys.size(), expected.size());
  for (size_t i = 0; i < ys.size(); ++i) EXPECT_NEAR(ys[i], expected[i], 1e-12) << i;
}

TEST(FlightPlanConfigTest, NoCoarsePartWhenStartingAtTheEntrance) {
  FlightPlanConfig c;
  c.start_xy_m = Eigen::Vector2d(0.0, 1.0);
  const std::vector<double> ys = c.TraverseGoalsY();
  ASSERT_EQ(ys.size(), 18u);
  EXPECT_NEAR(ys.front(), 1.05, 1e-12);
}

TEST(FlightPlanConfigTest, ThrowsOnEachInvalidField) {
  const auto throws = [](auto mutate) {
    FlightPlanConfig c;
    mutate(c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
  };
  throws([](FlightPlanConfig& c) { c.flight_altitude_m = kNaN; });
  throws([](FlightPlanConfig& c) { c.start_xy_m.x() = kNaN; });
  throws([](FlightPlanConfig& c) { c.flight_altitude_m = 0.0; });
  throws([](FlightPlanConfig& c) { c.vertical_speed_mps = 0.0; });
  throws([](FlightPlanConfig& c) { c.coarse_step_m = -0.1; });
  throws([](FlightPlanConfig& c) { c.fine_step_m = 0.0; });
  throws([](FlightPlanConfig& c) { c.coarse_until_y_m = -0.5; });
  throws([](FlightPlanConfig& c) { c.end_y_m = 1.0; });
  throws([](FlightPlanConfig& c) { c.landing_altitude_m = -0.01; });
  throws([](FlightPlanConfig& c) { c.landing_altitude_m = 0.5; });
  throws([](FlightPlanConfig& c) { c.position_tolerance_m = 0.0; });
  throws([](FlightPlanConfig& c) { c.velocity_tolerance_mps = -1.0; });
  throws([](FlightPlanConfig& c) { c.stable_steps = 0; });
  throws([](FlightPlanConfig& c) { c.min_goal_dwell_s = -1.0; });
  throws([](FlightPlanConfig& c) { c.goal_timeout_s = 10.0; });  // not above the 10 s dwell
  throws([](FlightPlanConfig& c) { c.fine_step_m = 1e-7; });     // too many goals
  FlightPlanConfig bad;
  bad.flight_altitude_m = -1.0;
  EXPECT_THROW(FlightPlan{bad}, std::invalid_argument);
}

TEST(FlightPlanTest, VisitsTakeoffEveryTraverseGoalAndLandingInOrder) {
  FlightPlanConfig c;
  c.min_goal_dwell_s = 0.0;
  FlightPlan plan(c);
  double t = 0.0;
  dynamics::State ground = dynamics::State::Zero();
  ground(2) = 0.03;
  PlanStep s = plan.Update(t, ground);
  EXPECT_EQ(s.plan_index, 0);
  EXPECT_EQ(s.phase, FlightPhase::kTakeoff);
  EXPECT_TRUE(s.goal_changed);
  std::vector<double> visited_y;
  std::vector<int> indices;
  while (!plan.finished()) {
    ASSERT_GT(StepsUntilChange(&plan, &t), 0);
    if (plan.current().phase == FlightPhase::kTraverse) visited_y.push_back(plan.current().goal(1));
    indices.push_back(plan.current().plan_index);
  }
  EXPECT_EQ(visited_y, c.TraverseGoalsY());
  ASSERT_EQ(static_cast<int>(indices.size()), plan.plan_length());  // 1 … 29 and finished at 29
  for (int i = 0; i + 1 < plan.plan_length(); ++i) EXPECT_EQ(indices[i], i + 1);
  EXPECT_EQ(plan.current().phase, FlightPhase::kFinished);
  EXPECT_NEAR(plan.current().goal(2), c.landing_altitude_m, 1e-12);
  EXPECT_NEAR(plan.current().goal(1), 1.9, 1e-12);
}

TEST(FlightPlanTest, AdvancesOnlyAfterStableStepsConsecutiveStableSteps) {
  FlightPlanConfig c;
  c.min_goal_dwell_s = 0.0;
  FlightPlan plan(c);
  double t = 0.0;
  dynamics::State x = dynamics::State::Zero();
  x(2) = c.flight_altitude_m;  // already at altitude: the take-off ramp has zero length
  x(0) = 0.08;                 // but 8 cm off the goal
  plan.Update(t, x);
  ASSERT_EQ(plan.current().plan_index, 0);
  ASSERT_EQ(plan.stable_count(), 0);
  // 24 steps inside the tolerances, then one outside: no advance, the count restarts.
  for (int k = 0; k < 24; ++k) {
    t += kDt;
    EXPECT_EQ(plan.Update(t, At(plan.current().goal)).plan_index, 0);
  }
  EXPECT_EQ(plan.stable_count(), 24);
  t += kDt;
  plan.Update(t, Offset(plan.current().goal, 0.08));  // 8 cm off: outside 0.075 m
  EXPECT_EQ(plan.stable_count(), 0);
  for (int k = 0; k < 24; ++k) {
    t += kDt;
    EXPECT_EQ(plan.Update(t, Offset(plan.current().goal, 0.07)).plan_index, 0);  // inside
  }
  t += kDt;
  const PlanStep s = plan.Update(t, Offset(plan.current().goal, 0.07));  // the 25th
  EXPECT_EQ(s.plan_index, 1);
  EXPECT_TRUE(s.goal_changed);
  EXPECT_NEAR(s.goal(1), 0.1, 1e-12);
  EXPECT_EQ(plan.stable_count(), 0);
}

TEST(FlightPlanTest, VelocityErrorAlsoBreaksStability) {
  FlightPlanConfig c;
  c.min_goal_dwell_s = 0.0;
  FlightPlan plan(c);
  double t = 0.0;
  dynamics::State x = dynamics::State::Zero();
  x(2) = c.flight_altitude_m;
  plan.Update(t, x);
  for (int k = 0; k < 100; ++k) {
    t += kDt;
    EXPECT_EQ(plan.Update(t, Offset(plan.current().goal, 0.0, 0.11)).plan_index, 0);
  }
  EXPECT_EQ(plan.stable_count(), 0);
}

TEST(FlightPlanTest, AtMostOneGoalPerMinimumDwell) {
  FlightPlanConfig c;  // 10 s dwell (paper §V-B)
  FlightPlan plan(c);
  double t = 0.0;
  dynamics::State x = dynamics::State::Zero();
  x(2) = c.flight_altitude_m;
  plan.Update(t, x);
  double issued = plan.goal_issued_time_s();
  for (int goal = 0; goal < 5; ++goal) {
    const int steps = StepsUntilChange(&plan, &t);
    ASSERT_GT(steps, 0);
    // Stable from the first step, so exactly the dwell decides: 10 s = 500 steps.
    EXPECT_NEAR(t - issued, 10.0, 1e-9);
    EXPECT_EQ(steps, 500);
    issued = plan.goal_issued_time_s();
    EXPECT_EQ(issued, t);
  }
}

TEST(FlightPlanTest, TimesOutWhenAGoalIsNeverReached) {
  FlightPlanConfig c;
  c.goal_timeout_s = 15.0;
  FlightPlan plan(c);
  double t = 0.0;
  dynamics::State far = dynamics::State::Zero();
  far(2) = c.flight_altitude_m;
  far(0) = 1.0;
  plan.Update(t, far);
  while (!plan.timed_out() && t < 100.0) {
    t += kDt;
    plan.Update(t, far);
  }
  EXPECT_TRUE(plan.timed_out());
  EXPECT_GT(t, 15.0);
  EXPECT_LT(t, 15.0 + 2 * kDt);
  EXPECT_EQ(plan.current().phase, FlightPhase::kTimedOut);
  const PlanStep after = plan.Update(t + 1.0, far);  // stays put
  EXPECT_EQ(after.phase, FlightPhase::kTimedOut);
  EXPECT_FALSE(after.goal_changed);
}

TEST(FlightPlanTest, TakeoffRampIsSmoothAndEndsAtTheFlightAltitude) {
  FlightPlanConfig c;
  FlightPlan plan(c);
  dynamics::State ground = dynamics::State::Zero();
  ground(2) = 0.03;
  double t = 0.0;
  PlanStep previous = plan.Update(t, ground);
  EXPECT_NEAR(previous.goal(2), 0.03, 1e-12);  // starts at the measured altitude
  EXPECT_NEAR(previous.goal(5), 0.0, 1e-12);   // at rest
  const double duration = 1.5 * (c.flight_altitude_m - 0.03) / c.vertical_speed_mps;
  double peak = 0.0;
  for (int k = 1; k * kDt <= duration + 1.0; ++k) {
    t = k * kDt;
    const PlanStep s = plan.Update(t, ground);  // the drone does not follow: no advance
    EXPECT_LE(std::abs(s.goal(5) - previous.goal(5)),
              6.0 * 0.47 / (duration * duration) * kDt + 1e-12);
    EXPECT_GE(s.goal(2), previous.goal(2));
    peak = std::max(peak, s.goal(5));
    previous = s;
  }
  EXPECT_NEAR(peak, c.vertical_speed_mps, 1e-3);
  EXPECT_NEAR(previous.goal(2), c.flight_altitude_m, 1e-12);
  EXPECT_EQ(previous.goal(5), 0.0);
  EXPECT_EQ(previous.plan_index, 0);
}

TEST(FlightPlanTest, StableCountStartsOnlyAfterTheRamp) {
  FlightPlanConfig c;
  c.min_goal_dwell_s = 0.0;
  FlightPlan plan(c);
  dynamics::State ground = dynamics::State::Zero();
  ground(2) = 0.03;
  double t = 0.0;
  plan.Update(t, ground);
  const double duration = 1.5 * (c.flight_altitude_m - 0.03) / c.vertical_speed_mps;
  // Following the ramp exactly: never counted as stable while it moves.
  while (t + kDt < duration) {
    t += kDt;
    plan.Update(t, At(plan.current().goal));
    dynamics::State follow = plan.current().goal;
    plan.Update(t, follow);
    EXPECT_EQ(plan.stable_count(), 0);
  }
  const int steps = StepsUntilChange(&plan, &t);
  EXPECT_GE(steps, c.stable_steps);
  EXPECT_LE(steps, c.stable_steps + 2);
}

TEST(FlightPlanTest, ThrowsOnNonFiniteOrBackwardInput) {
  FlightPlan plan(FlightPlanConfig{});
  dynamics::State x = dynamics::State::Zero();
  EXPECT_THROW(plan.Update(kNaN, x), std::invalid_argument);
  dynamics::State bad = x;
  bad(4) = kNaN;
  EXPECT_THROW(plan.Update(0.0, bad), std::invalid_argument);
  plan.Update(1.0, x);
  EXPECT_THROW(plan.Update(0.5, x), std::invalid_argument);
}

TEST(FlightPhaseTest, Names) {
  EXPECT_STREQ(FlightPhaseName(FlightPhase::kTakeoff), "takeoff");
  EXPECT_STREQ(FlightPhaseName(FlightPhase::kTraverse), "traverse");
  EXPECT_STREQ(FlightPhaseName(FlightPhase::kLanding), "landing");
  EXPECT_STREQ(FlightPhaseName(FlightPhase::kFinished), "finished");
  EXPECT_STREQ(FlightPhaseName(FlightPhase::kTimedOut), "timed_out");
}

}  // namespace
}  // namespace skyshield::mission
