#include "mission_core.h"

#include <stdexcept>

namespace skyshield::mission_service {

void MissionConfig::Validate() const {
  if (drone_id.empty()) throw std::invalid_argument("MissionConfig: empty drone_id");
  plan.Validate();
}

MissionCore::MissionCore(MissionConfig config) : config_((config.Validate(), std::move(config))), plan_(config_.plan) {
  config_.world.drone_id = config_.drone_id;
}

loop::GoalSample MissionCore::MakeGoal(uint64_t seq, const mission::PlanStep& step) const {
  loop::GoalSample goal;
  goal.drone_id = config_.drone_id;
  goal.seq = seq;
  goal.goal = step.goal;
  goal.plan_index = static_cast<uint32_t>(step.plan_index);
  goal.plan_complete = complete_;
  return goal;
}

loop::GoalSample MissionCore::InitialGoal() const {
  // Before the first state: take-off from the start position at the floor (the plan ramps from there).
  mission::PlanStep start;
  start.goal.head<2>() = config_.plan.start_xy_m;
  start.goal(2) = config_.plan.landing_altitude_m;
  start.plan_index = 0;
  return MakeGoal(0, start);
}

std::optional<loop::GoalSample> MissionCore::OnState(const loop::StateSample& state) {
  if (!loop::AcceptState(state, config_.drone_id, gate_, rejections_)) return std::nullopt;
  mission::PlanStep step;
  try {
    step = plan_.Update(state.sim_time_s, state.x);
  } catch (const std::invalid_argument& e) {
    // AcceptState already refuses what Update would (non-finite values, time going back): a second line.
    rejections_.Count("state", e.what());
    return std::nullopt;
  }
  complete_ = complete_ || plan_.finished() || plan_.timed_out();
  return MakeGoal(state.seq + 1, step);
}

}  // namespace skyshield::mission_service
