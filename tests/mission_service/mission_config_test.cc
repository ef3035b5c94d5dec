// The scenario → MissionConfig mapping, on the shipped canyon scenario: the plan, and the world sample the
// verifier builds its shield from (every wall, the footprint, the evaluation region).
#include "mission/mission_config.h"

#include <gtest/gtest.h>

#include "config/scenario_loader.h"
#include "loop/loop_validation.h"

namespace skyshield::mission_service {
namespace {

TEST(BuildMissionConfig, MapsThePlanAndTheWorld) {
  const config::Scenario scenario = config::LoadScenarioFile("deploy/scenarios/canyon.textproto");
  MissionConfig c = BuildMissionConfig(scenario);
  EXPECT_EQ(c.drone_id, MissionConfig{}.drone_id);
  EXPECT_EQ(c.world.scenario_name, scenario.name);
  const auto walls = scenario.sim.world.Obstacles();
  ASSERT_EQ(c.world.obstacles.size(), walls.size());
  ASSERT_FALSE(walls.empty());
  for (size_t i = 0; i < walls.size(); ++i) {
    EXPECT_EQ(c.world.obstacles[i].polygon_xy.size(), walls[i].vertices().size()) << i;
    EXPECT_EQ(c.world.obstacles[i].z_min_m, walls[i].z_min_m()) << i;
    EXPECT_EQ(c.world.obstacles[i].z_max_m, walls[i].z_max_m()) << i;
  }
  EXPECT_EQ(c.world.footprint_half_extents_m, scenario.shield.footprint_half_extents_m);
  EXPECT_EQ(c.world.eval_x_min_m, scenario.sim.world.regions().evaluation_x_min_m);
  EXPECT_EQ(c.world.eval_y_max_m, scenario.sim.world.regions().evaluation_y_max_m);
  EXPECT_EQ(c.plan.start_xy_m, scenario.flight_plan.start_xy_m);
  // What the mission publishes passes the verifier's boundary check.
  c.world.drone_id = c.drone_id;
  EXPECT_EQ(loop::CheckWorld(c.world, c.drone_id), std::nullopt);
  EXPECT_NO_THROW(MissionCore core(c));
}

}  // namespace
}  // namespace skyshield::mission_service
