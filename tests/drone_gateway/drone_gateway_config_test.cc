// The scenario → DroneGatewayConfig mapping and the scenario's simulated drone, on the shipped canyon scenario.
#include "drone_gateway/drone_gateway_config.h"

#include <cmath>

#include <gtest/gtest.h>

#include "config/scenario_loader.h"

namespace skyshield::drone_gateway {
namespace {

TEST(BuildDroneGatewayConfig, MapsTheScenarioAndKeepsTheCommandLineDefaults) {
  const config::Scenario scenario = config::LoadScenarioFile("deploy/scenarios/canyon.textproto");
  const DroneGatewayConfig c = BuildDroneGatewayConfig(scenario);
  EXPECT_EQ(c.quadrotor.mass_kg, scenario.quadrotor.mass_kg);
  EXPECT_EQ(c.quadrotor.thrust_max_n, scenario.quadrotor.thrust_max_n);
  EXPECT_EQ(c.dt_s, scenario.control_period_s);
  EXPECT_EQ(c.lqr.q_diag, scenario.lqr.q_diag);
  EXPECT_EQ(c.lqr.r_diag, scenario.lqr.r_diag);
  EXPECT_EQ(c.max_steps, static_cast<uint64_t>(std::ceil(scenario.max_duration_s / scenario.control_period_s)));
  const DroneGatewayConfig defaults;
  EXPECT_EQ(c.drone_id, defaults.drone_id);
  EXPECT_EQ(c.mode, defaults.mode);
  EXPECT_EQ(c.lockstep_command_timeout, defaults.lockstep_command_timeout);
  EXPECT_EQ(c.lockstep_wait_for_goal, defaults.lockstep_wait_for_goal);
  EXPECT_NO_THROW(c.Validate());
}

TEST(BuildSimBackend, StartsAtThePlansStartRestingOnTheFloor) {
  const config::Scenario scenario = config::LoadScenarioFile("deploy/scenarios/canyon.textproto");
  const auto backend = BuildSimBackend(scenario);
  const loop::StateSample s = backend->Measure();
  // Measured (noisy) position: within a few cm of the start.
  EXPECT_NEAR(s.x(0), scenario.flight_plan.start_xy_m.x(), 0.05);
  EXPECT_NEAR(s.x(1), scenario.flight_plan.start_xy_m.y(), 0.05);
  EXPECT_NEAR(s.x(2), scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z(), 0.05);
  EXPECT_FALSE(backend->collided());
}

TEST(BuildSimBackend, TheSeedDefaultsToTheScenariosAndAnExplicitOneIsUsed) {
  const config::Scenario scenario = config::LoadScenarioFile("deploy/scenarios/canyon.textproto");
  const auto a = BuildSimBackend(scenario);
  const auto b = BuildSimBackend(scenario, scenario.seeds.simulation);
  EXPECT_EQ(a->Measure().x, b->Measure().x);
}

}  // namespace
}  // namespace skyshield::drone_gateway
