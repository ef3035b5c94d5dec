#pragma once

#include <optional>
#include <string>

#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "mission/flight_plan.h"

namespace skyshield::mission_service {

struct MissionConfig {
  std::string drone_id = "cf1";
  mission::FlightPlanConfig plan;
  /// The `world` sample: obstacles, footprint and evaluation region (drone_id is filled in).
  loop::WorldSample world;
  /// @throws std::invalid_argument on an empty drone id or an invalid plan.
  void Validate() const;
};

/// The mission's logic without DDS: the paper's flight plan (§V-B, common/mission) fed with measured states.
/// Protocol: goal(0) before any state; after state(k), goal(k+1), one every step, so that the goal in force at
/// step k is final as soon as a goal with seq ≥ k exists.
class MissionCore {
 public:
  /// @throws std::invalid_argument for an invalid config.
  explicit MissionCore(MissionConfig config);

  loop::GoalSample InitialGoal() const;
  const loop::WorldSample& World() const { return config_.world; }
  /// The goal for step k + 1, or nullopt for a rejected sample (counted; never throws for any sample).
  std::optional<loop::GoalSample> OnState(const loop::StateSample& state);

  bool complete() const { return complete_; }
  const loop::RejectionCounter& rejections() const { return rejections_; }
  const mission::FlightPlan& plan() const { return plan_; }

 private:
  loop::GoalSample MakeGoal(uint64_t seq, const mission::PlanStep& step) const;

  MissionConfig config_;
  mission::FlightPlan plan_;
  loop::SequenceGate gate_;
  bool complete_ = false;
  loop::RejectionCounter rejections_;
};

}  // namespace skyshield::mission_service
