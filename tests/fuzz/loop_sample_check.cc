#include "loop_sample_check.h"

#include <type_traits>
#include <variant>

#include "loop/loop_validation.h"

namespace skyshield::fuzz {

std::optional<std::string> CheckLoopSample(const loop::LoopSample& sample, const std::string& drone_id) {
  const dynamics::Input u_lower(0.0, -0.5, -0.5);
  const dynamics::Input u_upper(0.6, 0.5, 0.5);
  return std::visit(
      [&](const auto& s) -> std::optional<std::string> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, loop::StateSample>) {
          return loop::CheckState(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::GoalSample>) {
          return loop::CheckGoal(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::ProposalSample>) {
          return loop::CheckProposal(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::BoundsSample>) {
          return loop::CheckBounds(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::CommandSample>) {
          return loop::CheckCommand(s, drone_id, u_lower, u_upper);
        } else if constexpr (std::is_same_v<T, loop::WorldSample>) {
          return loop::CheckWorld(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::TruthSample>) {
          return loop::CheckTruth(s, drone_id);
        } else if constexpr (std::is_same_v<T, loop::MocapPoseSample>) {
          return loop::CheckMocapPose(s, drone_id);
        } else {
          return std::nullopt;
        }
      },
      sample);
}

}  // namespace skyshield::fuzz
