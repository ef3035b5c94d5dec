#include "drone_gateway_core.h"

#include <algorithm>
#include <stdexcept>

namespace skyshield::drone_gateway {

void DroneGatewayConfig::Validate() const {
  quadrotor.Validate();
  if (drone_id.empty()) throw std::invalid_argument("DroneGatewayConfig: empty drone_id");
  if (!(dt_s > 0.0 && dt_s < 1.0)) throw std::invalid_argument("DroneGatewayConfig: dt_s must be in (0, 1) s");
  if (lockstep_command_timeout.count() <= 0) throw std::invalid_argument("DroneGatewayConfig: lockstep_command_timeout must be > 0");
}

DroneGatewayCore::DroneGatewayCore(DroneGatewayConfig config, std::unique_ptr<DroneBackend> backend)
    : config_((config.Validate(), std::move(config))),
      backend_(std::move(backend)),
      prediction_(config_.prediction_model, config_.quadrotor, config_.dt_s),
      failsafe_(prediction_.discrete(), config_.quadrotor, config_.lqr) {
  if (!backend_) throw std::invalid_argument("DroneGatewayCore: null backend");
}

loop::StateSample DroneGatewayCore::State() const {
  loop::StateSample s = backend_->Measure();
  s.drone_id = config_.drone_id;
  s.seq = step_;
  s.applied = last_applied_;
  s.applied_source = last_source_;
  return s;
}

std::optional<loop::TruthSample> DroneGatewayCore::Truth() const {
  auto truth = backend_->Truth();
  if (truth) {
    truth->drone_id = config_.drone_id;
    truth->state_seq = step_;
  }
  return truth;
}

void DroneGatewayCore::MarkPublished(Clock::time_point now) {
  published_at_ = now;
  published_ = true;
  // Real time: the first tick one period after state(0) (later ticks: one period after the previous, Advance).
  if (config_.mode == TimingMode::kRealTime && !next_tick_) next_tick_ = now + Period();
}

Clock::duration DroneGatewayCore::Period() const {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.dt_s));
}

void DroneGatewayCore::OnCommand(const loop::CommandSample& command, Clock::time_point now) {
  if (auto reason = loop::CheckCommand(command, config_.drone_id, config_.quadrotor.InputLower(), config_.quadrotor.InputUpper())) {
    rejections_.Count("command", *reason);
    return;
  }
  if (command.state_seq < step_) {
    rejections_.Count("command", "stale state_seq");
    return;
  }
  if (command.state_seq > step_) {
    rejections_.Count("command", "command for a future step");
    return;
  }
  if (command_) {
    rejections_.Count("command", "repeated state_seq");
    return;
  }
  if (published_) loop_latency_us_.Add(std::chrono::duration<double, std::micro>(now - published_at_).count());
  command_ = command;
}

void DroneGatewayCore::OnGoal(const loop::GoalSample& goal) {
  if (auto reason = loop::CheckGoal(goal, config_.drone_id)) {
    rejections_.Count("goal", *reason);
    return;
  }
  // The mission answers state(k) with goal(k+1): a goal beyond that is another flight's (e.g. the durable
  // history of a mission that flew before this gateway started) and must not end or pace this one.
  if (goal.seq > step_ + 1) {
    rejections_.Count("goal", "goal for a future step " + std::to_string(goal.seq) + " at step " + std::to_string(step_));
    return;
  }
  latest_goal_seq_ = std::max(latest_goal_seq_.value_or(0), goal.seq);
  if (goal.plan_complete) plan_complete_seq_ = std::min(plan_complete_seq_.value_or(goal.seq), goal.seq);
}

bool DroneGatewayCore::ReadyToAdvance(Clock::time_point now) const {
  if (config_.mode == TimingMode::kRealTime) return published_ && next_tick_ && now >= *next_tick_;
  const bool goal_ready = !config_.lockstep_wait_for_goal || (latest_goal_seq_ && *latest_goal_seq_ >= step_ + 1);
  if (command_ && goal_ready) return true;
  return published_ && now - published_at_ >= config_.lockstep_command_timeout;
}

Clock::time_point DroneGatewayCore::NextDeadline() const {
  if (!published_ || finished()) return Clock::time_point::max();
  if (config_.mode == TimingMode::kRealTime) return *next_tick_;
  return published_at_ + std::chrono::duration_cast<Clock::duration>(config_.lockstep_command_timeout);
}

void DroneGatewayCore::Advance(Clock::time_point now) {
  // Real time: the next tick one period after this one was flown, so that step k+1 gets a whole period
  // whatever this tick's lateness (a late tick delays the schedule rather than shortening the next step).
  if (config_.mode == TimingMode::kRealTime) next_tick_ = now + Period();
  dynamics::Input u;
  if (command_) {
    u = command_->u;
    last_source_ = command_->source;
    hold_goal_.reset();
    ++counters_.applied_commands;
  } else {
    // Local fail-safe: LQR hold at the position where the hold began (DESIGN §2).
    const loop::StateSample now_state = backend_->Measure();
    if (!hold_goal_) {
      dynamics::State hold = now_state.x;
      hold.tail<3>().setZero();
      hold_goal_ = hold;
    }
    prediction_.WriteStateOf(now_state.x, now_state.attitude_rad, &failsafe_x_);
    prediction_.WriteStateOf(*hold_goal_, Eigen::Vector3d::Zero(), &failsafe_goal_);
    u = failsafe_.Command(failsafe_x_, failsafe_goal_);
    last_source_ = loop::CommandSource::kFailsafe;
    ++counters_.failsafes;
    ++counters_.failsafe_no_command;
    if (config_.mode == TimingMode::kRealTime) ++counters_.missed_deadlines;
  }
  last_applied_ = backend_->Apply(u);
  command_.reset();
  published_ = false;
  ++step_;
  ++counters_.steps;
}

bool DroneGatewayCore::finished() const { return !finish_reason().empty(); }

std::string DroneGatewayCore::finish_reason() const {
  if (backend_->collided()) return "collided";
  if (config_.stop_when_plan_complete && plan_complete_seq_ && step_ >= *plan_complete_seq_) return "plan_complete";
  if (config_.max_steps > 0 && step_ >= config_.max_steps) return "max_steps";
  return "";
}

}  // namespace skyshield::drone_gateway
