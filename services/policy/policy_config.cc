#include "policy_config.h"

namespace skyshield::policy {

PolicyConfig BuildPolicyConfig(const config::Scenario& scenario) {
  PolicyConfig c;
  c.quadrotor = scenario.quadrotor;
  c.dt_s = scenario.control_period_s;
  c.lqr = scenario.lqr;
  c.prediction_model = scenario.prediction_model;
  c.learner = scenario.policy;
  return c;
}

}  // namespace skyshield::policy
