#include "shield/action_replacement.h"

#include <exception>
#include <string>

namespace skyshield::shield {

const char* ToString(CommandSource source) { return source == CommandSource::kPolicy ? "policy" : "backup"; }

ActionReplacement::ActionReplacement(const SafetyFunction& safety_function, const control::LqrBackupController& backup,
                                     const dynamics::QuadrotorParams& params)
    : safety_function_(safety_function), backup_(backup), hover_(params.HoverInput()) {}

ShieldDecision ActionReplacement::Decide(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& goal,
                                         const dynamics::Input& proposed, const zonotope::Box& W) const noexcept {
  ShieldDecision decision;
  const Eigen::Vector3d delta_u = proposed - hover_;
  decision.verdict = safety_function_.Evaluate(x, delta_u, W);
  if (decision.verdict.safe) {
    decision.command = proposed;
    decision.source = CommandSource::kPolicy;
    return decision;
  }
  decision.source = CommandSource::kBackup;
  try {
    decision.command = backup_.Command(x, goal);
  } catch (const std::exception& e) {
    decision.command = hover_;
    decision.verdict = SafetyVerdict::Unsafe(SafetyReason::kInvalidInput, std::string("no backup: ") + e.what());
  }
  return decision;
}

}  // namespace skyshield::shield
