#include "synthetic_flight.h"

#include "config/scenario_loader.h"

namespace skyshield::testing {

std::string SmallCanyonPath() { return std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto"; }

config::Scenario SmallCanyon() { return config::LoadScenarioFile(SmallCanyonPath()); }

std::vector<loop::TimedSample> MakeSyntheticFlight(const SyntheticFlightSpec& spec, const config::Scenario& scenario) {
  std::vector<loop::TimedSample> out;
  const double dt = scenario.control_period_s;
  const dynamics::Input hover = scenario.quadrotor.HoverInput();
  int64_t now = spec.start_ns;
  const auto push = [&](loop::LoopSample sample) {
    now += 100'000;
    out.push_back(loop::TimedSample{std::move(sample), now});
  };
  loop::WorldSample world;
  world.drone_id = spec.drone_id;
  world.scenario_name = scenario.name;
  world.footprint_half_extents_m = scenario.shield.footprint_half_extents_m;
  push(world);
  uint64_t trained = 0, skipped = 0;
  for (int k = 0; k < spec.steps; ++k) {
    loop::StateSample state;
    state.drone_id = spec.drone_id;
    state.seq = static_cast<uint64_t>(k);
    state.stamp_ns = now;
    state.sim_time_s = k * dt;
    state.x << 0.0, spec.y0_m + k * spec.dy_per_step_m, 0.5, 0.0, spec.dy_per_step_m / dt + spec.vy_offset(k), 0.0;
    state.applied = hover;
    state.applied_source = k == 0 ? loop::CommandSource::kNone : loop::CommandSource::kPolicy;
    push(state);
    if (k % spec.goal_every == 0) {
      loop::GoalSample goal;
      goal.drone_id = spec.drone_id;
      goal.seq = static_cast<uint64_t>(k);
      goal.stamp_ns = now;
      goal.goal << 0.0, spec.y0_m + (k + spec.goal_every) * spec.dy_per_step_m, 0.5, 0.0, 0.0, 0.0;
      goal.plan_index = static_cast<uint32_t>(k / spec.goal_every + 1);
      push(goal);
    }
    loop::TruthSample truth;
    truth.drone_id = spec.drone_id;
    truth.state_seq = state.seq;
    truth.stamp_ns = now;
    truth.true_position_m = state.x.head<3>();
    truth.true_velocity_mps = state.x.tail<3>();
    truth.min_clearance_m = 0.05;
    push(truth);
    if (k > 0) (spec.trained(k) ? trained : skipped) += 1;
    loop::ProposalSample proposal;
    proposal.drone_id = spec.drone_id;
    proposal.state_seq = state.seq;
    proposal.stamp_ns = now;
    proposal.u = hover;
    proposal.policy_version = trained;
    proposal.skipped_training_steps = skipped;
    proposal.training_loss = trained > 0 ? 1.0 / static_cast<double>(trained) : 0.0;
    push(proposal);
    loop::BoundsSample bounds;
    bounds.drone_id = spec.drone_id;
    bounds.state_seq = state.seq;
    bounds.stamp_ns = now;
    bounds.lower.setConstant(-1.0);
    bounds.upper.setConstant(1.0);
    bounds.lower(4) = -spec.bound_vy;
    bounds.upper(4) = spec.bound_vy;
    bounds.kind = loop::BoundsKind::kLearned;
    push(bounds);
    loop::CommandSample command;
    command.drone_id = spec.drone_id;
    command.state_seq = state.seq;
    command.stamp_ns = state.stamp_ns + 500'000;  // 0.5 ms after the state
    command.u = hover;
    command.safe = spec.safe(k);
    command.source = command.safe ? loop::CommandSource::kPolicy : loop::CommandSource::kBackup;
    command.reason = command.safe ? "safe" : "not_recoverable";
    command.verify_time_us = 10.0 + k;
    command.bounds_kind = loop::BoundsKind::kLearned;
    command.proposal_received = true;
    push(command);
  }
  return out;
}

}  // namespace skyshield::testing
