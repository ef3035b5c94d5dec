#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "config/scenario.h"
#include "safety_verifier_core.h"

namespace skyshield::safety_verifier {

/// The verifier's configuration for a scenario: quadrotor, control period, shield, LQR weights, worst case from
/// scenario.worst_case_envelope. The one mapping used by the service and by `skyshield replay`, so that a replay
/// decides exactly as the live verifier did.
/// @param input_wait the service's --input-wait-ms; @param bounds_staleness_steps its --bounds-staleness-steps.
SafetyVerifierConfig BuildSafetyVerifierConfig(const config::Scenario& scenario, const std::string& drone_id,
                                               std::chrono::milliseconds input_wait = SafetyVerifierConfig{}.lockstep_wait,
                                               uint64_t bounds_staleness_steps = SafetyVerifierConfig{}.bounds_staleness_steps,
                                               TimingMode mode = TimingMode::kLockstep);

}  // namespace skyshield::safety_verifier
