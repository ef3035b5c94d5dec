#include "safety_verifier_core.h"

#include <stdexcept>

#include <algorithm>

#include "shield/bounds_floor.h"
#include "zonotope/convex_prism.h"
#include "zonotope/disjointness.h"
#include "zonotope/zonotope.h"

namespace skyshield::safety_verifier {
namespace {

constexpr size_t kKeepPerTopic = 16;  // samples kept per topic while their state is pending

}  // namespace

void SafetyVerifierConfig::Validate() const {
  quadrotor.Validate();
  if (!(dt_s > 0.0 && dt_s < 1.0)) throw std::invalid_argument("SafetyVerifierConfig: dt_s must be in (0, 1) s");
  if (worst_case.dimension() != 6) throw std::invalid_argument("SafetyVerifierConfig: worst_case must be 6-D");
  if (lockstep_wait.count() <= 0 || realtime_decision_delay.count() < 0) {
    throw std::invalid_argument("SafetyVerifierConfig: waits must be positive");
  }
  if (dead_after_missing_steps < 1) throw std::invalid_argument("SafetyVerifierConfig: dead_after_missing_steps must be >= 1");
  if (drone_id.empty()) throw std::invalid_argument("SafetyVerifierConfig: empty drone_id");
  if (!(min_bounds_fraction >= 0.0 && min_bounds_fraction <= 1.0)) {
    throw std::invalid_argument("SafetyVerifierConfig: min_bounds_fraction must be in [0, 1]");
  }
  if (max_forward_steps < 1) throw std::invalid_argument("SafetyVerifierConfig: max_forward_steps must be >= 1");
  if (goal_writer_silence_steps < 1) throw std::invalid_argument("SafetyVerifierConfig: goal_writer_silence_steps must be >= 1");
  shield.Validate(6, 3);
  prediction_model.Validate();
}

SafetyVerifierCore::SafetyVerifierCore(SafetyVerifierConfig config)
    : config_((config.Validate(), std::move(config))),
      prediction_(config_.prediction_model, config_.quadrotor, config_.dt_s),
      backup_(prediction_.discrete(), config_.quadrotor, config_.lqr),
      state_gate_(loop::SequenceGate::Options{config_.max_forward_steps, 3}),
      goal_writer_(config_.goal_writer_silence_steps),
      obstacles_(config_.shield.obstacles) {
  footprint_ = config_.shield.footprint_half_extents_m;
  prediction_.ExtendDisturbanceBox(config_.worst_case.lower(), config_.worst_case.upper(), &W_lower_, &W_upper_);
  W_ = zonotope::Box(W_lower_, W_upper_);
}

template <typename Sample>
void SafetyVerifierCore::Keep(std::map<uint64_t, Sample>& by_seq, uint64_t seq, const Sample& sample) {
  by_seq[seq] = sample;
  while (by_seq.size() > kKeepPerTopic) by_seq.erase(by_seq.begin());
}

void SafetyVerifierCore::OnWorld(const loop::WorldSample& world) {
  if (auto reason = loop::CheckWorld(world, config_.drone_id)) {
    rejections_.Count("world", *reason);
    return;
  }
  // The scenario's walls stay whatever the sample says: the world can add obstacles and grow the footprint,
  // never remove or shrink them.
  shield::ShieldParams params = config_.shield;
  try {
    for (const loop::PrismSample& prism : world.obstacles) {
      params.obstacles.emplace_back(prism.polygon_xy, prism.z_min_m, prism.z_max_m);
    }
    params.footprint_half_extents_m = config_.shield.footprint_half_extents_m.cwiseMax(world.footprint_half_extents_m);
    params.target_half_widths = prediction_.TargetHalfWidths(params.target_half_widths);
    auto shield = std::make_unique<shield::ReachabilityShield>(prediction_.discrete().A_d, prediction_.discrete().B_d,
                                                               std::move(params));
    replacement_ = std::make_unique<shield::ActionReplacement>(*shield, backup_, config_.quadrotor);
    obstacles_ = shield->params().obstacles;
    footprint_ = shield->params().footprint_half_extents_m;
    shield_ = std::move(shield);
  } catch (const std::invalid_argument& e) {
    rejections_.Count("world", e.what());  // e.g. a non-convex obstacle: keep the previous world
  }
}

void SafetyVerifierCore::OnGoal(const loop::GoalSample& goal, const loop::WriterId& writer) {
  if (auto reason = loop::CheckGoal(goal, config_.drone_id)) {
    rejections_.Count("goal", *reason);
    return;
  }
  if (!goal_writer_.Offer(writer, state_gate_.last().value_or(0))) {
    rejections_.Count("goal", "goal from another writer than the mission's");
    // Pacing only (Ready): a restarted mission's goals are refused for goal_writer_silence_steps, and waiting
    // for the dead one's would make each of those lockstep steps wait lockstep_wait.
    other_writer_goal_seq_ = goal.seq;
    return;
  }
  if (state_gate_.last() && goal.seq > *state_gate_.last() + config_.max_forward_steps) {
    rejections_.Count("goal", "goal for a step too far ahead");
    return;
  }
  // A goal is steered to only if the way from the last admitted goal to it is clear (GoalPathIsClear); else the
  // last admitted goal stays in force at its step (the mission did publish for it, so lockstep need not wait).
  loop::GoalSample kept = goal;
  if (admitted_goal_ && !GoalPathIsClear(*admitted_goal_, goal.goal)) {
    rejections_.Count("goal", "the way to the goal crosses an obstacle: the last admitted goal is kept");
    ++counters_.goals_refused;
    kept.goal = *admitted_goal_;
  } else if (!admitted_goal_ && !GoalPathIsClear(goal.goal, goal.goal)) {
    rejections_.Count("goal", "goal inside an obstacle");
    ++counters_.goals_refused;
    return;
  }
  admitted_goal_ = kept.goal;
  Keep(goals_, goal.seq, kept);
}

bool SafetyVerifierCore::GoalPathIsClear(const dynamics::State& from, const dynamics::State& to) const {
  // The footprint swept along the segment from → to: the zonotope with centre the midpoint, the footprint's
  // three half-extents and half the segment as generators (a Minkowski sum of a box and a segment), tested
  // exactly against each prism (zonotope::AreDisjoint, separating axes).
  Eigen::Matrix3d box = footprint_.asDiagonal();
  Eigen::MatrixXd generators(3, 4);
  generators.leftCols<3>() = box;
  generators.col(3) = 0.5 * (to.head<3>() - from.head<3>());
  const zonotope::Zonotope swept(0.5 * (from.head<3>() + to.head<3>()), generators);
  for (const zonotope::ConvexPrism& prism : obstacles_) {
    if (!zonotope::AreDisjoint(swept, prism).disjoint) return false;
  }
  return true;
}

void SafetyVerifierCore::OnState(const loop::StateSample& state, Clock::time_point now) {
  if (!loop::AcceptState(state, config_.drone_id, state_gate_, rejections_)) return;
  ++counters_.states;
  if (pending_) ++counters_.skipped_states;  // a newer state supersedes an undecided one
  pending_ = state;
  pending_deadline_ = now + (config_.mode == TimingMode::kLockstep
                                 ? std::chrono::duration_cast<Clock::duration>(config_.lockstep_wait)
                                 : std::chrono::duration_cast<Clock::duration>(config_.realtime_decision_delay));
}

template <typename Sample>
const char* SafetyVerifierCore::RefuseForStep(const std::map<uint64_t, Sample>& by_seq, uint64_t state_seq) const {
  if (state_gate_.last() && state_seq + kKeepPerTopic < *state_gate_.last()) return "stale state_seq";
  if (state_gate_.last() && state_seq > *state_gate_.last() + config_.max_forward_steps) return "state_seq too far ahead";
  if (by_seq.count(state_seq) != 0) return "repeated state_seq";
  return nullptr;
}

void SafetyVerifierCore::OnProposal(const loop::ProposalSample& proposal) {
  if (auto reason = loop::CheckProposal(proposal, config_.drone_id)) {
    rejections_.Count("action_proposal", *reason);
    return;
  }
  if (const char* refused = RefuseForStep(proposals_, proposal.state_seq)) {
    rejections_.Count("action_proposal", refused);
    return;
  }
  Keep(proposals_, proposal.state_seq, proposal);
}

void SafetyVerifierCore::OnBounds(const loop::BoundsSample& bounds) {
  if (auto reason = loop::CheckBounds(bounds, config_.drone_id)) {
    rejections_.Count("disturbance_bounds", *reason);
    return;
  }
  if (const char* refused = RefuseForStep(bounds_, bounds.state_seq)) {
    rejections_.Count("disturbance_bounds", refused);
    return;
  }
  Keep(bounds_, bounds.state_seq, bounds);
}

bool SafetyVerifierCore::Ready(const loop::StateSample& state) const {
  if (config_.mode == TimingMode::kRealTime) {
    return proposals_.count(state.seq) != 0 && bounds_.count(state.seq) != 0;
  }
  // Lockstep: wait for each input unless its source is presumed dead; the goal in force at k must be final,
  // i.e. the mission has published for step k (it publishes every step).
  const bool proposal_ok = proposals_.count(state.seq) != 0 || proposal_missing_streak_ >= config_.dead_after_missing_steps;
  const bool bounds_ok = bounds_.count(state.seq) != 0 || bounds_missing_streak_ >= config_.dead_after_missing_steps;
  const bool goal_ok = (!goals_.empty() && goals_.rbegin()->first >= state.seq) ||
                       (other_writer_goal_seq_ && (*other_writer_goal_seq_ == state.seq || *other_writer_goal_seq_ == state.seq + 1));
  return proposal_ok && bounds_ok && goal_ok && shield_ != nullptr;
}

std::optional<loop::CommandSample> SafetyVerifierCore::Poll(Clock::time_point now) {
  if (!pending_) return std::nullopt;
  const bool expired = now >= pending_deadline_;
  if (!Ready(*pending_) && !expired) return std::nullopt;
  if (expired && config_.mode == TimingMode::kLockstep && !Ready(*pending_)) ++counters_.timeouts;
  loop::StateSample state = std::move(*pending_);
  pending_.reset();
  pending_deadline_ = Clock::time_point::max();
  return Decide(state);
}

Clock::time_point SafetyVerifierCore::NextDeadline() const { return pending_ ? pending_deadline_ : Clock::time_point::max(); }

loop::CommandSample SafetyVerifierCore::Decide(const loop::StateSample& state) {
  loop::CommandSample command;
  command.drone_id = config_.drone_id;
  command.state_seq = state.seq;
  prediction_.WriteStateOf(state.x, state.attitude_rad, &x_model_);
  prediction_.WriteStateOf(GoalInForce(state.seq, state.x), Eigen::Vector3d::Zero(), &goal_model_);
  const DisturbanceChoice W_choice = SelectDisturbanceBox(state.seq);
  command.bounds_kind = W_choice.kind;
  const auto proposal_it = proposals_.find(state.seq);
  command.proposal_received = proposal_it != proposals_.end();
  CountInputs(state.seq, W_choice, command.proposal_received);

  const auto started = Clock::now();
  ChooseCommand(state, command.proposal_received ? &proposal_it->second : nullptr, command);
  command.verify_time_us = std::chrono::duration<double, std::micro>(Clock::now() - started).count();
  CountCommand(command);
  // Inputs for steps up to k are no longer needed.
  proposals_.erase(proposals_.begin(), proposals_.upper_bound(state.seq));
  return command;
}

dynamics::State SafetyVerifierCore::GoalInForce(uint64_t seq, const dynamics::State& x) const {
  const auto goal_it = goals_.upper_bound(seq);
  if (goal_it != goals_.begin()) return std::prev(goal_it)->second.goal;
  dynamics::State hold = x;
  hold.tail<3>().setZero();
  return hold;
}

SafetyVerifierCore::DisturbanceChoice SafetyVerifierCore::SelectDisturbanceBox(uint64_t seq) {
  const auto bounds_it = bounds_.upper_bound(seq);
  if (bounds_it != bounds_.begin()) {
    const loop::BoundsSample& b = std::prev(bounds_it)->second;
    if (b.state_seq + config_.bounds_staleness_steps >= seq) {
      if (ClipBounds(b.lower, b.upper)) ++counters_.bounds_clipped;
      prediction_.ExtendDisturbanceBox(bounds_lower_, bounds_upper_, &W_lower_, &W_upper_);
      W_.Assign(W_lower_, W_upper_);
      return DisturbanceChoice{b.kind, true};
    }
  }
  prediction_.ExtendDisturbanceBox(config_.worst_case.lower(), config_.worst_case.upper(), &W_lower_, &W_upper_);
  W_.Assign(W_lower_, W_upper_);
  return DisturbanceChoice{loop::BoundsKind::kWorstCase, false};
}

bool SafetyVerifierCore::ClipBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return shield::FloorAndClipBounds(lower, upper, config_.worst_case.lower(), config_.worst_case.upper(),
                                    config_.min_bounds_fraction, &bounds_lower_, &bounds_upper_);
}

void SafetyVerifierCore::CountInputs(uint64_t seq, const DisturbanceChoice& W_choice, bool proposal_received) {
  if (bounds_.count(seq) != 0) {
    bounds_missing_streak_ = 0;
  } else {
    ++bounds_missing_streak_;
  }
  if (!W_choice.fresh) ++counters_.worst_case_fallbacks;
  if (proposal_received) {
    proposal_missing_streak_ = 0;
  } else {
    ++proposal_missing_streak_;
    ++counters_.missing_proposals;
  }
}

void SafetyVerifierCore::ChooseCommand(const loop::StateSample& state, const loop::ProposalSample* proposal,
                                       loop::CommandSample& command) {
  // Without a world the obstacles are unknown, and without a proposal there is nothing to check: nothing can
  // be proven safe, the backup flies.
  const char* unverifiable = shield_ == nullptr ? "no_world" : proposal == nullptr ? "no_proposal" : nullptr;
  if (unverifiable != nullptr) {
    command.u = backup_.Command(x_model_, goal_model_);
    command.source = loop::CommandSource::kBackup;
    command.safe = false;
    command.reason = unverifiable;
    return;
  }
  // The walls are hit by the true position: grow the footprint by the estimate's error bound (DESIGN §3).
  shield_->SetPositionUncertainty(state.position_std_m);
  const shield::ShieldDecision decision = replacement_->Decide(x_model_, goal_model_, proposal->u, W_);
  command.u = decision.command;
  command.source = decision.source == shield::CommandSource::kPolicy ? loop::CommandSource::kPolicy : loop::CommandSource::kBackup;
  command.safe = decision.verdict.safe;
  command.reason = shield::ToString(decision.verdict.reason);
  command.verdict_step = decision.verdict.step;
  if (!decision.verdict.safe) {
    // The backup flies regardless (nothing better is known); whether the shield can prove it is said and counted.
    const shield::SafetyVerdict backup = shield_->Evaluate(x_model_, command.u - config_.quadrotor.HoverInput(), W_);
    if (!backup.safe) {
      command.reason += kBackupUnprovenSuffix;
      ++counters_.backup_unproven;
    }
  }
}

void SafetyVerifierCore::CountCommand(const loop::CommandSample& command) {
  verify_time_us_.Add(command.verify_time_us);
  ++counters_.commands;
  if (command.safe) {
    ++counters_.safe;
  } else {
    ++counters_.replaced;
  }
}

}  // namespace skyshield::safety_verifier
