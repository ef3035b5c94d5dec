#include "drone_gateway_core.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skyshield::drone_gateway {

void DroneGatewayConfig::Validate() const {
  quadrotor.Validate();
  if (drone_id.empty()) throw std::invalid_argument("DroneGatewayConfig: empty drone_id");
  if (!(dt_s > 0.0 && dt_s < 1.0)) throw std::invalid_argument("DroneGatewayConfig: dt_s must be in (0, 1) s");
  if (lockstep_command_timeout.count() <= 0) throw std::invalid_argument("DroneGatewayConfig: lockstep_command_timeout must be > 0");
  if (!(landing_speed_mps > 0.0 && landing_speed_mps <= 5.0)) throw std::invalid_argument("DroneGatewayConfig: landing_speed_mps must be in (0, 5]");
  if (!std::isfinite(landing_altitude_m)) throw std::invalid_argument("DroneGatewayConfig: landing_altitude_m must be finite");
  if (!(landed_tolerance_m > 0.0)) throw std::invalid_argument("DroneGatewayConfig: landed_tolerance_m must be > 0");
  if (!(failsafe_land_after_s >= 0.0 && failsafe_land_after_s <= 3600.0)) {
    throw std::invalid_argument("DroneGatewayConfig: failsafe_land_after_s must be in [0, 3600]");
  }
  if (!(max_landing_s > 0.0 && max_landing_s <= 3600.0)) throw std::invalid_argument("DroneGatewayConfig: max_landing_s must be in (0, 3600]");
  if (goal_writer_silence_steps < 1) throw std::invalid_argument("DroneGatewayConfig: goal_writer_silence_steps must be >= 1");
}

DroneGatewayCore::DroneGatewayCore(DroneGatewayConfig config, std::unique_ptr<DroneBackend> backend)
    : config_((config.Validate(), std::move(config))),
      backend_(std::move(backend)),
      prediction_(config_.prediction_model, config_.quadrotor, config_.dt_s),
      failsafe_(prediction_.discrete(), config_.quadrotor, config_.lqr),
      goal_writer_(config_.goal_writer_silence_steps) {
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
  if (config_.mode == TimingMode::kRealTime) {
    if (const auto received = backend_->StateReceivedAt()) {
      state_age_ms_.Add(std::chrono::duration<double, std::milli>(now - *received).count());
    }
  }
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
  if (landing_) return;  // landing: no command is applied any more (not a fault of the command)
  if (published_) loop_latency_us_.Add(std::chrono::duration<double, std::micro>(now - published_at_).count());
  command_ = command;
  if (config_.mode == TimingMode::kRealTime && published_ && backend_->AppliesOnArrival()) {
    last_applied_ = backend_->Apply(command.u);  // validated above: finite and in U
    applied_on_arrival_ = true;
  }
}

void DroneGatewayCore::OnMocapPose(const loop::MocapPoseSample& pose) {
  if (auto reason = loop::CheckMocapPose(pose, config_.drone_id)) {
    rejections_.Count("mocap_pose", *reason);
    return;
  }
  const loop::SequenceGate::Result result = mocap_gate_.Offer(pose.seq);
  if (result != loop::SequenceGate::Result::kAccepted) {
    rejections_.Count("mocap_pose", loop::RejectionReason(result));
    return;
  }
  backend_->OnMocapPose(pose);
}

void DroneGatewayCore::OnGoal(const loop::GoalSample& goal, const WriterId& writer) {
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
  // One mission: the first writer of an in-order goal. Another writer's goals (a second mission, a forged plan_complete) are
  // refused while it is alive; one silent for goal_writer_silence_steps is taken to be gone (a restart).
  if (!goal_writer_.Offer(writer, step_)) {
    rejections_.Count("goal", "goal from another writer than the mission's");
    if (goal.seq == step_ + 1) next_goal_from_other_writer_ = true;  // pacing only (OnGoal)
    return;
  }
  latest_goal_seq_ = std::max(latest_goal_seq_.value_or(0), goal.seq);
  if (goal.plan_complete) plan_complete_seq_ = std::min(plan_complete_seq_.value_or(goal.seq), goal.seq);
}

void DroneGatewayCore::BeginLanding(const std::string& why) {
  if (landing_ || finished()) return;
  const loop::StateSample now_state = backend_->Measure();
  Landing landing;
  landing.why = why;
  landing.goal = now_state.x;
  landing.goal.tail<3>().setZero();
  landing.started_step = step_;
  landing_ = std::move(landing);
}

dynamics::Input DroneGatewayCore::FailsafeInput(const loop::StateSample& now_state, const dynamics::State& goal) {
  prediction_.WriteStateOf(now_state.x, now_state.attitude_rad, &failsafe_x_);
  prediction_.WriteStateOf(goal, Eigen::Vector3d::Zero(), &failsafe_goal_);
  return failsafe_.Command(failsafe_x_, failsafe_goal_);
}

dynamics::Input DroneGatewayCore::LandingInput(const loop::StateSample& now_state) {
  Landing& l = *landing_;
  const double z = now_state.x(2);
  const bool down = z <= config_.landing_altitude_m + config_.landed_tolerance_m && std::abs(now_state.x(5)) < 0.05;
  if (down) {
    l.outcome = "landed";
  } else if (static_cast<double>(step_ - l.started_step) * config_.dt_s >= config_.max_landing_s) {
    l.outcome = "landing_timeout";
  }
  // The goal descends at the landing speed (its velocity says so, so the LQR leads rather than lags) to the
  // landing altitude at the (x, y) where the landing began.
  const double step_down = config_.landing_speed_mps * config_.dt_s;
  l.goal(2) = std::max(config_.landing_altitude_m, std::min(l.goal(2), z) - step_down);
  l.goal(5) = l.goal(2) > config_.landing_altitude_m ? -config_.landing_speed_mps : 0.0;
  return FailsafeInput(now_state, l.goal);
}

bool DroneGatewayCore::ReadyToAdvance(Clock::time_point now) const {
  if (config_.mode == TimingMode::kRealTime) return published_ && next_tick_ && now >= *next_tick_;
  if (landing_) return published_;  // lockstep: a landing waits for no one
  const bool goal_ready = !config_.lockstep_wait_for_goal || (latest_goal_seq_ && *latest_goal_seq_ >= step_ + 1) ||
                          next_goal_from_other_writer_;
  if (command_ && goal_ready) return true;
  return published_ && now - published_at_ >= config_.lockstep_command_timeout;
}

Clock::time_point DroneGatewayCore::NextDeadline() const {
  if (!published_ || finished()) return Clock::time_point::max();
  if (config_.mode == TimingMode::kRealTime) return *next_tick_;
  if (landing_) return published_at_;
  return published_at_ + std::chrono::duration_cast<Clock::duration>(config_.lockstep_command_timeout);
}

void DroneGatewayCore::Advance(Clock::time_point now) {
  // Real time: ticks on absolute deadlines, tick k+1 = tick k + dt, so the rate does not drift with the
  // loop's own latency (50.00 Hz over a flight). A tick more than a period late skips ahead (counted) rather
  // than flying a burst of steps to catch up.
  if (config_.mode == TimingMode::kRealTime) {
    tick_lateness_us_.Add(std::chrono::duration<double, std::micro>(now - *next_tick_).count());
    if (last_flown_) tick_interval_ms_.Add(std::chrono::duration<double, std::milli>(now - *last_flown_).count());
    last_flown_ = now;
    next_tick_ = *next_tick_ + Period();
    if (*next_tick_ <= now) {
      ++counters_.late_ticks;
      next_tick_ = now + Period();
    }
    if (backend_->LocksTickToState()) LockTickToState(now);
  }
  if (!landing_) {
    const std::string trouble = backend_->Trouble();
    if (!trouble.empty()) BeginLanding(trouble);
  }
  dynamics::Input u;
  if (applied_on_arrival_) {
    // command(k) went to the drone when it arrived; the tick only moves on (a landing begun since flies from
    // the next step).
    last_source_ = command_->source;
    hold_goal_.reset();
    failsafe_streak_ = 0;
    ++counters_.applied_commands;
  } else if (landing_) {
    u = LandingInput(backend_->Measure());
    last_source_ = loop::CommandSource::kFailsafe;
    ++counters_.landing_steps;
  } else if (command_) {
    u = command_->u;
    last_source_ = command_->source;
    hold_goal_.reset();
    failsafe_streak_ = 0;
    ++counters_.applied_commands;
  } else {
    // Local fail-safe: LQR hold at the position where the hold began (DESIGN §2).
    const loop::StateSample now_state = backend_->Measure();
    if (!hold_goal_) {
      dynamics::State hold = now_state.x;
      hold.tail<3>().setZero();
      hold_goal_ = hold;
    }
    u = FailsafeInput(now_state, *hold_goal_);
    last_source_ = loop::CommandSource::kFailsafe;
    ++counters_.failsafes;
    ++counters_.failsafe_no_command;
    if (config_.mode == TimingMode::kRealTime) ++counters_.missed_deadlines;
    ++failsafe_streak_;
  }
  if (!applied_on_arrival_) last_applied_ = backend_->Apply(u);
  applied_on_arrival_ = false;
  command_.reset();
  next_goal_from_other_writer_ = false;
  published_ = false;
  ++step_;
  ++counters_.steps;
  if (!landing_ && config_.failsafe_land_after_s > 0.0 &&
      static_cast<double>(failsafe_streak_) * config_.dt_s >= config_.failsafe_land_after_s - 1e-9) {
    BeginLanding(std::to_string(failsafe_streak_) + " fail-safe steps");
  }
}

void DroneGatewayCore::LockTickToState(Clock::time_point now) {
  // A first-order phase lock: the drone's states come once a period on its own clock (a log block per control
  // period), the latest at `received`; the next is due one period later, and the tick is best just after it
  // (kTickAfterState: the last block decoded, the state assembled). Each tick moves halfway towards that, at most
  // a quarter period: from any phase it settles within a few ticks, and follows a drifting clock.
  const auto received = backend_->StateReceivedAt();
  const Clock::duration period = Period();
  if (!received || now - *received >= period) return;  // no state this period: nothing to lock to
  const Clock::duration target_error = (*received + period + kTickAfterState) - *next_tick_;
  // The error modulo the period, in [−period/2, period/2): a tick one period early or late is in phase.
  Clock::duration error = ((target_error + period / 2) % period + period) % period - period / 2;
  error = std::clamp<Clock::duration>(error / 2, -period / 4, period / 4);
  // Never closer than half a period after this tick, even when it was flown late: no burst of steps.
  next_tick_ = std::max<Clock::time_point>(*next_tick_ + error, now + period / 2);
}

bool DroneGatewayCore::finished() const { return !finish_reason().empty(); }

void DroneGatewayCore::EmergencyStop() {
  if (emergency_stopped_) return;
  emergency_stopped_ = true;
  backend_->EmergencyStop();
}

std::string DroneGatewayCore::finish_reason() const {
  if (emergency_stopped_) return "emergency_stop";
  if (backend_->collided()) return "collided";
  if (landing_ && !landing_->outcome.empty()) return landing_->outcome + " after " + landing_->why;
  // A landing in progress ends only by its own outcome (landed, timed out): the mission's end of plan does not cut
  // it short, and the reason it began stays the flight's (a lost link, a low battery, a stop request).
  if (landing_) return config_.max_steps > 0 && step_ >= config_.max_steps ? "max_steps" : "";
  if (config_.stop_when_plan_complete && plan_complete_seq_ && step_ >= *plan_complete_seq_) return "plan_complete";
  if (config_.max_steps > 0 && step_ >= config_.max_steps) return "max_steps";
  return "";
}

}  // namespace skyshield::drone_gateway
