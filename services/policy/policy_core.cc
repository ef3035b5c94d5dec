#include "policy_core.h"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "learning/policy_checkpoint.h"

namespace skyshield::policy {
namespace {

constexpr size_t kKeepGoals = 16;        // goals kept (the newest with seq <= k is needed)
constexpr size_t kKeepOutstanding = 16;  // proposals awaiting their command
constexpr double kActionMatchTolerance = 1e-9;

std::string Vector(const Eigen::Vector3d& v) {
  return "[" + std::to_string(v(0)) + ", " + std::to_string(v(1)) + ", " + std::to_string(v(2)) + "]";
}

}  // namespace

void PolicyConfig::Validate() const {
  quadrotor.Validate();
  lqr.Validate();
  learner.Validate();
  if (!(dt_s > 0.0 && dt_s < 1.0)) throw std::invalid_argument("PolicyConfig: dt_s must be in (0, 1) s, got " + std::to_string(dt_s));
  if (drone_id.empty()) throw std::invalid_argument("PolicyConfig: empty drone_id");
  if (lockstep_goal_wait.count() <= 0) {
    throw std::invalid_argument("PolicyConfig: lockstep_goal_wait must be positive, got " +
                                std::to_string(lockstep_goal_wait.count()) + " ms");
  }
  if (checkpoint_every_trained_steps < 1) {
    throw std::invalid_argument("PolicyConfig: checkpoint_every_trained_steps must be >= 1, got " +
                                std::to_string(checkpoint_every_trained_steps));
  }
  constexpr double kSlack = 1e-12;
  const Eigen::Vector3d mean_lower = learner.policy.action_center - learner.policy.action_half_range;
  const Eigen::Vector3d mean_upper = learner.policy.action_center + learner.policy.action_half_range;
  if ((mean_lower.array() < quadrotor.InputLower().array() - kSlack).any() ||
      (mean_upper.array() > quadrotor.InputUpper().array() + kSlack).any()) {
    throw std::invalid_argument("PolicyConfig: the policy's mean range " + Vector(mean_lower) + " .. " + Vector(mean_upper) +
                                " is not inside U = " + Vector(quadrotor.InputLower()) + " .. " +
                                Vector(quadrotor.InputUpper()));
  }
}

PolicyCore::PolicyCore(PolicyConfig config)
    : config_((config.Validate(), std::move(config))),
      prediction_(config_.prediction_model, config_.quadrotor, config_.dt_s),
      teacher_(prediction_.discrete(), config_.quadrotor, config_.lqr),
      learner_(config_.learner) {
  if (!config_.resume_path.empty()) learning::LoadPolicyCheckpoint(config_.resume_path, &learner_);
}

void PolicyCore::OnGoal(const loop::GoalSample& goal) {
  if (auto reason = loop::CheckGoal(goal, config_.drone_id)) {
    rejections_.Count("goal", *reason);
    return;
  }
  goals_[goal.seq] = goal;
  while (goals_.size() > kKeepGoals) goals_.erase(goals_.begin());
}

void PolicyCore::OnState(const loop::StateSample& state, Clock::time_point now) {
  if (!loop::AcceptState(state, config_.drone_id, state_gate_, rejections_)) return;
  ++counters_.states;
  if (pending_) ++counters_.superseded_states;  // the verifier has moved on to the newer state as well
  pending_ = state;
  pending_deadline_ = config_.mode == TimingMode::kLockstep
                          ? now + std::chrono::duration_cast<Clock::duration>(config_.lockstep_goal_wait)
                          : now;
}

bool PolicyCore::GoalFinal(uint64_t seq) const { return !goals_.empty() && goals_.rbegin()->first >= seq; }

Clock::time_point PolicyCore::NextDeadline() const { return pending_ ? pending_deadline_ : Clock::time_point::max(); }

std::optional<loop::ProposalSample> PolicyCore::Poll(Clock::time_point now) {
  if (!pending_) return std::nullopt;
  const bool lockstep = config_.mode == TimingMode::kLockstep;
  const bool final_goal = !lockstep || GoalFinal(pending_->seq);
  // Lockstep: the verdict on the previous proposal must be learned from before the next proposal, or the
  // arrival order of command(k−1) and state(k) (different writers) would decide the weights used at k.
  // state(k) says who flew step k−1: after a fail-safe step no verdict on proposal(k−1) will come.
  const bool previous_answered = !lockstep || pending_->seq == 0 || outstanding_.count(pending_->seq - 1) == 0 ||
                                 pending_->applied_source == loop::CommandSource::kFailsafe ||
                                 pending_->applied_source == loop::CommandSource::kNone;
  if ((!final_goal || !previous_answered) && now < pending_deadline_) return std::nullopt;
  if (!final_goal) ++counters_.goal_timeouts;
  if (!previous_answered) ++counters_.command_timeouts;
  loop::StateSample state = std::move(*pending_);
  pending_.reset();
  pending_deadline_ = Clock::time_point::max();
  return Propose(state);
}

dynamics::State PolicyCore::GoalInForce(const loop::StateSample& state) {
  // The goal in force at step k: the newest with seq <= k; without any, hover at the current position.
  const auto it = goals_.upper_bound(state.seq);
  if (it != goals_.begin()) return std::prev(it)->second.goal;
  ++counters_.without_goal;
  dynamics::State hover = state.x;
  hover.tail<3>().setZero();
  return hover;
}

loop::ProposalSample PolicyCore::Propose(const loop::StateSample& state) {
  const dynamics::State goal = GoalInForce(state);
  const auto started = Clock::now();
  // Both are finite (CheckState, CheckGoal), so Propose cannot throw.
  learning::ActionProposal proposal = learner_.Propose(state.x, goal);
  propose_time_us_.Add(std::chrono::duration<double, std::micro>(Clock::now() - started).count());

  loop::ProposalSample sample;
  sample.drone_id = config_.drone_id;
  sample.state_seq = state.seq;
  sample.u = proposal.action;
  sample.policy_version = static_cast<uint64_t>(learner_.trained_steps());
  sample.skipped_training_steps = static_cast<uint64_t>(learner_.skipped_steps());
  // NaN before the first training step: published as 0 (every sample field is finite, DESIGN §2).
  sample.training_loss = std::isfinite(learner_.last_loss()) ? learner_.last_loss() : 0.0;
  ++counters_.proposals;

  outstanding_[state.seq] =
      Outstanding{std::move(proposal), prediction_.StateOf(state.x, state.attitude_rad), prediction_.GoalOf(goal)};
  while (outstanding_.size() > kKeepOutstanding) {
    outstanding_.erase(outstanding_.begin());
    ++counters_.unanswered_proposals;
  }
  return sample;
}

void PolicyCore::OnCommand(const loop::CommandSample& command) {
  if (auto reason = loop::CheckCommand(command, config_.drone_id, config_.quadrotor.InputLower(), config_.quadrotor.InputUpper())) {
    rejections_.Count("command", *reason);
    return;
  }
  const auto it = outstanding_.find(command.state_seq);
  if (it == outstanding_.end()) {
    rejections_.Count("command", "no outstanding proposal for state_seq " + std::to_string(command.state_seq));
    return;
  }
  // Commands answer states in order: older proposals will not be answered any more.
  for (auto older = outstanding_.begin(); older != it; older = outstanding_.erase(older)) ++counters_.unanswered_proposals;
  const Outstanding outstanding = std::move(it->second);
  outstanding_.erase(it);

  const bool applied = command.source == loop::CommandSource::kPolicy;
  if (applied && !((command.u - outstanding.proposal.action).cwiseAbs().array() <= kActionMatchTolerance).all()) {
    rejections_.Count("command", "POLICY command for state_seq " + std::to_string(command.state_seq) +
                                     " differs from the proposed action");
    return;
  }
  // The teacher u^r: the backup's action for the same state and goal (paper §IV-B). Finite inputs, bounded by
  // the sample limits, so it cannot overflow; fail closed all the same (no training on a bad teacher).
  dynamics::Input u_teacher;
  try {
    u_teacher = teacher_.Command(outstanding.x, outstanding.goal);
  } catch (const std::invalid_argument& e) {
    rejections_.Count("command", std::string("teacher action: ") + e.what());
    return;
  }
  learner_.Learn(outstanding.proposal, u_teacher, applied);
  if (!applied) {
    ++counters_.skipped;
    return;
  }
  ++counters_.trained;
  if (!config_.checkpoint_path.empty() && learner_.trained_steps() % config_.checkpoint_every_trained_steps == 0) {
    try {
      WriteCheckpoint();
    } catch (const learning::CheckpointError& e) {
      ++counters_.checkpoint_failures;
      last_checkpoint_error_ = e.what();
    }
  }
}

void PolicyCore::WriteCheckpoint() {
  if (config_.checkpoint_path.empty()) return;
  learning::SavePolicyCheckpoint(learner_, config_.checkpoint_path);
  ++counters_.checkpoints_written;
}

}  // namespace skyshield::policy
