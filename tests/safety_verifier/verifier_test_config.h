#pragma once

#include <chrono>

#include <Eigen/Core>

#include "safety_verifier/safety_verifier_core.h"

namespace skyshield::safety_verifier::testing {

/// The verifier's configuration in its unit tests: drone cf1, a 250 ms lockstep wait, the quadrotor's deviation
/// input box and a small worst-case disturbance box.
inline SafetyVerifierConfig TestConfig(TimingMode mode = TimingMode::kLockstep) {
  SafetyVerifierConfig c;
  c.drone_id = "cf1";
  c.mode = mode;
  c.lockstep_wait = std::chrono::milliseconds(250);
  c.shield.deviation_input_box = zonotope::Box(c.quadrotor.DeviationInputLower(), c.quadrotor.DeviationInputUpper());
  Eigen::VectorXd r(6);
  r << 0.002, 0.002, 0.002, 0.03, 0.03, 0.03;
  c.worst_case = zonotope::Box(-r, r);
  return c;
}

}  // namespace skyshield::safety_verifier::testing
