#pragma once

#include <nlohmann/json.hpp>

#include "control/lqr_backup_controller.h"
#include "dynamics/quadrotor_params.h"
#include "shield/shield_params.h"
#include "zonotope/box.h"

namespace skyshield::cli {

/// One offline shield check, as read from JSON by `skyshield verify` (format in README "skyshield verify").
struct VerifyCase {
  dynamics::State state;
  dynamics::State goal;
  dynamics::Input action;                  ///< absolute [thrust N, roll rad, pitch rad].
  zonotope::Box disturbance{Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};  ///< per-step W.
  dynamics::QuadrotorParams quadrotor;
  double dt_s = 0.02;
  shield::ShieldParams shield;
  control::LqrWeights lqr;
};

/// Parses and validates a case. Optional sections ("params", "obstacles") take the documented defaults.
/// @throws util::InputError naming the field on any missing, unknown, mistyped, non-finite or out-of-range value.
VerifyCase ParseVerifyCase(const nlohmann::json& document);

/// Runs the shield (paper eq. 13–14) on the case: {"safe", "reason", "detail", "step", "obstacle_index",
/// "command": {"thrust_n", "roll_rad", "pitch_rad"}, "source"}; "detail", "step" and
/// "obstacle_index" only when unsafe.
nlohmann::json EvaluateVerifyCase(const VerifyCase& verify_case);

}  // namespace skyshield::cli
