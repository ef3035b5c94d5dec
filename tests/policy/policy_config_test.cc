// The scenario → PolicyConfig mapping, on the shipped canyon scenario: every mapped field, and a core that the
// real scenario's configuration constructs (its action scaling fits U).
#include "policy/policy_config.h"

#include <gtest/gtest.h>

#include "config/scenario_loader.h"

namespace skyshield::policy {
namespace {

TEST(BuildPolicyConfig, MapsTheScenarioAndKeepsTheCommandLineDefaults) {
  const config::Scenario scenario = config::LoadScenarioFile("deploy/scenarios/canyon.textproto");
  const PolicyConfig c = BuildPolicyConfig(scenario);
  EXPECT_EQ(c.quadrotor.mass_kg, scenario.quadrotor.mass_kg);
  EXPECT_EQ(c.quadrotor.thrust_max_n, scenario.quadrotor.thrust_max_n);
  EXPECT_EQ(c.quadrotor.max_tilt_rad, scenario.quadrotor.max_tilt_rad);
  EXPECT_EQ(c.dt_s, scenario.control_period_s);
  EXPECT_EQ(c.lqr.q_diag, scenario.lqr.q_diag);
  EXPECT_EQ(c.lqr.r_diag, scenario.lqr.r_diag);
  EXPECT_EQ(c.learner.policy.hidden_sizes, scenario.policy.policy.hidden_sizes);
  EXPECT_EQ(c.learner.policy.action_center, scenario.policy.policy.action_center);
  EXPECT_EQ(c.learner.policy.action_half_range, scenario.policy.policy.action_half_range);
  EXPECT_EQ(c.learner.policy.init_seed, scenario.seeds.policy_init);
  EXPECT_EQ(c.learner.sampling_seed, scenario.seeds.policy_sampling);
  EXPECT_EQ(c.learner.adam.learning_rate, scenario.policy.adam.learning_rate);
  const PolicyConfig defaults;
  EXPECT_EQ(c.drone_id, defaults.drone_id);
  EXPECT_EQ(c.mode, defaults.mode);
  EXPECT_EQ(c.lockstep_goal_wait, defaults.lockstep_goal_wait);
  EXPECT_TRUE(c.checkpoint_path.empty());
  EXPECT_TRUE(c.resume_path.empty());
  EXPECT_NO_THROW(PolicyCore core(c));
}

}  // namespace
}  // namespace skyshield::policy
