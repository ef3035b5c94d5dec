#pragma once

#include "config/scenario.h"
#include "disturbance_predictor_core.h"

namespace skyshield::disturbance_predictor {

/// The scenario's part of the predictor's configuration: quadrotor (A_d, B_d, u_hover), control period and the
/// DLU (horizon = the shield's, envelope = the scenario's worst case, restrictive iff the scenario's mode is
/// restrictive). The drone id comes from the command line, as may an override of the mode.
DisturbancePredictorConfig BuildDisturbancePredictorConfig(const config::Scenario& scenario);
/// The same for a run in `mode` (kFixedBox: the DLU as in the learned mode, and the scenario's fixed box published).
/// @throws util::InputError naming fixed_box if mode is kFixedBox and the scenario has none.
DisturbancePredictorConfig BuildDisturbancePredictorConfig(const config::Scenario& scenario, config::ShieldMode mode);

}  // namespace skyshield::disturbance_predictor
