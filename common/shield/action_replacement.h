#pragma once

#include <Eigen/Core>

#include "control/lqr_backup_controller.h"
#include "dynamics/quadrotor_params.h"
#include "shield/safety_function.h"

namespace skyshield::shield {

/// Who produced the command that is applied.
enum class CommandSource { kPolicy, kBackup };

/// "policy" or "backup".
const char* ToString(CommandSource source);

/// The applied command and the verdict behind it.
struct ShieldDecision {
  dynamics::Input command;   ///< absolute input [thrust N, roll rad, pitch rad].
  CommandSource source = CommandSource::kBackup;
  SafetyVerdict verdict;
};

/// The action replacement unit (paper eq. 13): u^s = u if φ(x, u) = 1, else the backup u^r, here the LQR
/// δu = −K(x − g) clipped to U. The proposal is judged in deviation coordinates δu = u − u_hover.
class ActionReplacement {
 public:
  /// Both references must outlive this object.
  ActionReplacement(const SafetyFunction& safety_function, const control::LqrBackupController& backup,
                    const dynamics::QuadrotorParams& params);

  /// Never throws. A non-finite state or goal (no backup can be computed) yields the hover input with an
  /// invalid-input verdict and source kBackup; downstream fail-safes (the gateway) must treat it as such.
  /// @param x         current state in the model's coordinates (dynamics::PredictionModel::StateOf).
  /// @param goal      goal state g, same coordinates (dynamics::PredictionModel::GoalOf).
  /// @param proposed  the policy's absolute input.
  /// @param W         per-step disturbance box.
  ShieldDecision Decide(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& goal, const dynamics::Input& proposed,
                        const zonotope::Box& W) const noexcept;

 private:
  const SafetyFunction& safety_function_;
  const control::LqrBackupController& backup_;
  dynamics::Input hover_;
};

}  // namespace skyshield::shield
