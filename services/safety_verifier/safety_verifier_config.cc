#include "safety_verifier_config.h"

namespace skyshield::safety_verifier {

SafetyVerifierConfig BuildSafetyVerifierConfig(const config::Scenario& scenario, const std::string& drone_id,
                                               std::chrono::milliseconds input_wait, uint64_t bounds_staleness_steps,
                                               TimingMode mode) {
  SafetyVerifierConfig config;
  config.drone_id = drone_id;
  config.quadrotor = scenario.quadrotor;
  config.dt_s = scenario.control_period_s;
  config.prediction_model = scenario.prediction_model;
  config.shield = scenario.shield;
  config.lqr = scenario.lqr;
  config.worst_case = zonotope::Box(scenario.worst_case_envelope.lower, scenario.worst_case_envelope.upper);
  config.min_bounds_fraction = scenario.min_bounds_fraction;
  config.mode = mode;
  config.lockstep_wait = input_wait;
  config.bounds_staleness_steps = bounds_staleness_steps;
  return config;
}

}  // namespace skyshield::safety_verifier
