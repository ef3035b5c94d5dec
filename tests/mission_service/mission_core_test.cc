// The mission's protocol: goal(0) first, then goal(k+1) after each state(k), with bad samples rejected.
#include "mission/mission_core.h"

#include <limits>

#include <gtest/gtest.h>

namespace skyshield::mission_service {
namespace {

MissionConfig Config() {
  MissionConfig config;
  config.drone_id = "cf1";
  config.plan.min_goal_dwell_s = 0.0;
  config.world.scenario_name = "test";
  return config;
}

loop::StateSample State(uint64_t seq, double z) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.sim_time_s = 0.02 * static_cast<double>(seq);
  s.x << 0.0, 0.0, z, 0.0, 0.0, 0.0;
  return s;
}

TEST(MissionCore, PublishesTheGoalForTheNextStepAfterEachState) {
  MissionCore core(Config());
  EXPECT_EQ(core.InitialGoal().seq, 0u);
  EXPECT_EQ(core.World().drone_id, "cf1");
  for (uint64_t k = 0; k < 50; ++k) {
    const auto goal = core.OnState(State(k, 0.03));
    ASSERT_TRUE(goal.has_value());
    EXPECT_EQ(goal->seq, k + 1);
    EXPECT_EQ(goal->drone_id, "cf1");
    EXPECT_FALSE(goal->plan_complete);
  }
  // Taking off: the goal's altitude ramps up from the floor.
  EXPECT_GT(core.OnState(State(50, 0.03))->goal(2), 0.03);
}

TEST(MissionCore, RejectsBadStates) {
  MissionCore core(Config());
  loop::StateSample wrong = State(0, 0.03);
  wrong.drone_id = "other";
  EXPECT_FALSE(core.OnState(wrong).has_value());
  loop::StateSample nan = State(0, 0.03);
  nan.x(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(core.OnState(nan).has_value());
  EXPECT_TRUE(core.OnState(State(3, 0.03)).has_value());
  EXPECT_FALSE(core.OnState(State(3, 0.03)).has_value());
  EXPECT_FALSE(core.OnState(State(2, 0.03)).has_value());
  EXPECT_EQ(core.rejections().count("state"), 4u);
}

// Before: a state whose sim_time_s went back made FlightPlan::Update throw out of the mission's event loop (and
// `skyshield up` then stopped the gateway too); one state with seq 2⁶³ latched the gate for the rest of the flight.
TEST(MissionCore, HostileStatesAreRejectedAndCountedNeverThrown) {
  MissionCore core(Config());
  for (uint64_t k = 0; k < 10; ++k) ASSERT_TRUE(core.OnState(State(k, 0.03)).has_value());
  loop::StateSample back = State(10, 0.03);
  back.sim_time_s = 0.01;
  std::optional<loop::GoalSample> goal;
  EXPECT_NO_THROW(goal = core.OnState(back));
  EXPECT_FALSE(goal.has_value());
  EXPECT_FALSE(core.OnState(State(uint64_t{1} << 63, 0.03)).has_value());
  const auto next = core.OnState(State(10, 0.03));
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->seq, 11u);
  EXPECT_EQ(core.rejections().count("state"), 2u);
}

TEST(MissionConfig, ValidatePreconditionsThrow) {
  MissionConfig config = Config();
  config.drone_id.clear();
  EXPECT_THROW(MissionCore{config}, std::invalid_argument);
  config = Config();
  config.plan.flight_altitude_m = -1.0;
  EXPECT_THROW(MissionCore{config}, std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::mission_service
