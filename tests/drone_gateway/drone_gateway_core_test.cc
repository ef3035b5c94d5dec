// The gateway's logic without DDS: applying valid commands, the local fail-safe on a missing or invalid
// command, and rejection of commands for another drone or step, non-finite or outside U.
#include "drone_gateway/drone_gateway_core.h"

#include <limits>

#include <gtest/gtest.h>

namespace skyshield::drone_gateway {
namespace {

using namespace std::chrono_literals;

/// A test double: the discrete linear model, recording what it was asked to apply.
class LinearBackend final : public DroneBackend {
 public:
  LinearBackend() : model_(dynamics::DiscretizeZeroOrderHold(dynamics::LinearizeAtHover({}), 0.02)) { x_ << 0.0, 0.0, 0.5, 0.0, 0.0, 0.0; }
  loop::StateSample Measure() const override {
    loop::StateSample s;
    s.x = x_;
    s.sim_time_s = 0.02 * static_cast<double>(steps_);
    return s;
  }
  dynamics::Input Apply(const dynamics::Input& u) override {
    applied_.push_back(u);
    x_ = dynamics::PredictLinear(model_, x_, u - dynamics::QuadrotorParams{}.HoverInput());
    ++steps_;
    return u;
  }
  std::optional<loop::TruthSample> Truth() const override { return std::nullopt; }
  bool collided() const override { return collided_; }
  std::string name() const override { return "linear"; }
  void OnMocapPose(const loop::MocapPoseSample& pose) override { mocap_poses_.push_back(pose); }
  bool AppliesOnArrival() const override { return applies_on_arrival_; }
  std::optional<Clock::time_point> StateReceivedAt() const override { return state_received_at_; }
  bool LocksTickToState() const override { return locks_tick_; }

  bool applies_on_arrival_ = false;
  std::optional<Clock::time_point> state_received_at_;
  bool locks_tick_ = false;
  std::vector<dynamics::Input> applied_;
  std::vector<loop::MocapPoseSample> mocap_poses_;
  bool collided_ = false;

 private:
  dynamics::DiscreteLinearModel model_;
  dynamics::State x_;
  int steps_ = 0;
};

loop::CommandSample Command(uint64_t seq, double pitch = 0.01) {
  loop::CommandSample c;
  c.drone_id = "cf1";
  c.state_seq = seq;
  c.u << dynamics::QuadrotorParams{}.HoverThrustN(), 0.0, pitch;
  c.source = loop::CommandSource::kPolicy;
  c.safe = true;
  c.reason = "safe";
  return c;
}

class GatewayTest : public ::testing::Test {
 protected:
  GatewayTest() {
    auto backend = std::make_unique<LinearBackend>();
    backend_ = backend.get();
    DroneGatewayConfig config;
    config.max_steps = 100;
    config.lockstep_command_timeout = 500ms;
    core_ = std::make_unique<DroneGatewayCore>(config, std::move(backend));
  }
  LinearBackend* backend_;
  std::unique_ptr<DroneGatewayCore> core_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(GatewayTest, AppliesAValidCommandAndReportsItInTheNextState) {
  EXPECT_EQ(core_->State().seq, 0u);
  EXPECT_EQ(core_->State().applied_source, loop::CommandSource::kNone);
  core_->MarkPublished(t0_);
  EXPECT_FALSE(core_->ReadyToAdvance(t0_ + 1ms));
  core_->OnCommand(Command(0), t0_ + 1ms);
  ASSERT_TRUE(core_->ReadyToAdvance(t0_ + 1ms));
  core_->Advance(t0_ + 1ms);
  ASSERT_EQ(backend_->applied_.size(), 1u);
  EXPECT_EQ(backend_->applied_[0], Command(0).u);
  const loop::StateSample next = core_->State();
  EXPECT_EQ(next.seq, 1u);
  EXPECT_EQ(next.applied, Command(0).u);
  EXPECT_EQ(next.applied_source, loop::CommandSource::kPolicy);
  EXPECT_EQ(core_->counters().applied_commands, 1u);
  EXPECT_EQ(core_->loop_latency_us().count(), 1u);
}

TEST_F(GatewayTest, NoCommandInTimeFliesTheFailsafeHoldAtTheLatchedPosition) {
  core_->MarkPublished(t0_);
  EXPECT_FALSE(core_->ReadyToAdvance(t0_ + 499ms));
  EXPECT_TRUE(core_->ReadyToAdvance(t0_ + 500ms));
  core_->Advance(t0_ + 500ms);
  EXPECT_EQ(core_->State().applied_source, loop::CommandSource::kFailsafe);
  // Hover at the latched position: LQR at zero error gives the hover input.
  EXPECT_TRUE(backend_->applied_[0].isApprox(dynamics::QuadrotorParams{}.HoverInput(), 1e-12));
  EXPECT_EQ(core_->counters().failsafes, 1u);
  // A valid command afterwards is applied again.
  core_->MarkPublished(t0_ + 1s);
  core_->OnCommand(Command(1), t0_ + 1s);
  core_->Advance(t0_ + 1s);
  EXPECT_EQ(core_->State().applied_source, loop::CommandSource::kPolicy);
}

TEST_F(GatewayTest, InvalidCommandsAreRejectedCountedAndTheFailsafeFlies) {
  core_->MarkPublished(t0_);
  loop::CommandSample wrong_drone = Command(0);
  wrong_drone.drone_id = "cf2";
  core_->OnCommand(wrong_drone, t0_);
  loop::CommandSample nan = Command(0);
  nan.u(1) = std::numeric_limits<double>::quiet_NaN();
  core_->OnCommand(nan, t0_);
  core_->OnCommand(Command(0, 1.0), t0_);  // pitch outside U
  core_->OnCommand(Command(3), t0_);       // future step
  loop::CommandSample no_source = Command(0);
  no_source.source = loop::CommandSource::kNone;
  core_->OnCommand(no_source, t0_);
  EXPECT_FALSE(core_->ReadyToAdvance(t0_ + 1ms));
  EXPECT_EQ(core_->rejections().count("command"), 5u);
  core_->Advance(t0_ + 600ms);
  EXPECT_EQ(core_->State().applied_source, loop::CommandSource::kFailsafe);
  // Step 1: a replay of command(0) is stale; a duplicate of command(1) is refused after the first.
  core_->MarkPublished(t0_ + 1s);
  core_->OnCommand(Command(0), t0_ + 1s);
  core_->OnCommand(Command(1), t0_ + 1s);
  core_->OnCommand(Command(1, 0.02), t0_ + 1s);
  EXPECT_EQ(core_->rejections().count("command"), 7u);
  core_->Advance(t0_ + 1s);
  EXPECT_EQ(backend_->applied_.back(), Command(1).u);
}

loop::MocapPoseSample MocapPose(uint64_t seq) {
  loop::MocapPoseSample m;
  m.drone_id = "cf1";
  m.seq = seq;
  m.position_m << 0.1, 0.2, 0.3 + 0.01 * static_cast<double>(seq);
  m.quaternion_xyzw << 0.0, 0.0, 0.0, 1.0;
  return m;
}

// mocap_pose: valid poses of this drone in increasing frames reach the backend; another drone's, non-finite,
// non-unit or repeated frames are rejected and counted under "mocap_pose", never forwarded.
TEST_F(GatewayTest, MocapPosesAreValidatedAndHandedToTheBackend) {
  core_->OnMocapPose(MocapPose(1));
  core_->OnMocapPose(MocapPose(2));
  loop::MocapPoseSample other = MocapPose(3);
  other.drone_id = "cf2";
  core_->OnMocapPose(other);
  loop::MocapPoseSample nan = MocapPose(3);
  nan.position_m.x() = std::numeric_limits<double>::quiet_NaN();
  core_->OnMocapPose(nan);
  loop::MocapPoseSample not_unit = MocapPose(3);
  not_unit.quaternion_xyzw << 0.0, 0.0, 0.0, 2.0;
  core_->OnMocapPose(not_unit);
  core_->OnMocapPose(MocapPose(2));  // repeated frame
  core_->OnMocapPose(MocapPose(1));  // older frame
  core_->OnMocapPose(MocapPose(40));  // frames dropped by the bridge: still the stream
  ASSERT_EQ(backend_->mocap_poses_.size(), 3u);
  EXPECT_EQ(backend_->mocap_poses_[0].seq, 1u);
  EXPECT_EQ(backend_->mocap_poses_[1].seq, 2u);
  EXPECT_EQ(backend_->mocap_poses_[2].seq, 40u);
  EXPECT_EQ(backend_->mocap_poses_[2].position_m, MocapPose(40).position_m);
  EXPECT_EQ(core_->rejections().count("mocap_pose"), 5u);
  EXPECT_NE(core_->rejections().Summary().find("mocap_pose"), std::string::npos) << core_->rejections().Summary();
}

TEST_F(GatewayTest, FinishesOnPlanCompleteCollisionOrMaxSteps) {
  EXPECT_FALSE(core_->finished());
  loop::GoalSample goal;
  goal.drone_id = "cf1";
  goal.plan_complete = true;
  core_->OnGoal(goal);
  EXPECT_EQ(core_->finish_reason(), "plan_complete");
  backend_->collided_ = true;
  EXPECT_EQ(core_->finish_reason(), "collided");
}

loop::GoalSample Goal(uint64_t seq, bool plan_complete = false) {
  loop::GoalSample g;
  g.drone_id = "cf1";
  g.seq = seq;
  g.goal << 0.0, 0.0, 0.5, 0.0, 0.0, 0.0;
  g.plan_complete = plan_complete;
  return g;
}

TEST_F(GatewayTest, PlanCompleteTakesEffectAtTheGoalsSeq) {
  for (uint64_t k = 0; k < 3; ++k) {
    EXPECT_FALSE(core_->finished()) << k;
    core_->OnGoal(Goal(k + 1, k + 1 == 3));  // the mission's answer to state(k); the last applies from state 3 on
    EXPECT_FALSE(core_->finished()) << k;
    core_->MarkPublished(t0_);
    core_->OnCommand(Command(k), t0_);
    core_->Advance(t0_);
  }
  EXPECT_EQ(core_->step(), 3u);
  EXPECT_EQ(core_->finish_reason(), "plan_complete");
}

TEST_F(GatewayTest, AGoalBeyondTheNextStepIsAnotherFlightsAndRejected) {
  // E.g. the durable goal history of a mission that flew before this gateway started: plan_complete at 500.
  core_->OnGoal(Goal(500, true));
  EXPECT_EQ(core_->rejections().count("goal"), 1u);
  core_->OnGoal(Goal(1));  // goal(k+1) for state 0: in order
  EXPECT_EQ(core_->rejections().count("goal"), 1u);
  for (uint64_t k = 0; k < 3; ++k) {
    core_->MarkPublished(t0_);
    core_->OnCommand(Command(k), t0_);
    core_->Advance(t0_);
  }
  EXPECT_FALSE(core_->finished());
}

TEST(DroneGatewayLockstep, WaitsForTheNextGoalAsWellAsTheCommand) {
  DroneGatewayConfig config;
  config.lockstep_wait_for_goal = true;
  config.lockstep_command_timeout = 500ms;
  DroneGatewayCore core(config, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  core.MarkPublished(t0);
  core.OnCommand(Command(0), t0);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 1ms));  // goal(1) not there yet
  core.OnGoal(Goal(0));
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 1ms));  // the goal in force at 0 is not the one for 1
  core.OnGoal(Goal(1));
  EXPECT_TRUE(core.ReadyToAdvance(t0 + 1ms));
  core.Advance(t0 + 1ms);
  // No goal(2) ever: the command timeout still advances (with the command that arrived).
  core.MarkPublished(t0 + 2ms);
  core.OnCommand(Command(1), t0 + 2ms);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 100ms));
  EXPECT_TRUE(core.ReadyToAdvance(t0 + 502ms));
}

TEST_F(GatewayTest, LockstepDeadlineIsTheCommandTimeoutOfThePublishedState) {
  EXPECT_EQ(core_->NextDeadline(), Clock::time_point::max());  // nothing published: nothing to wait for
  core_->MarkPublished(t0_);
  EXPECT_EQ(core_->NextDeadline(), t0_ + 500ms);
  // The deadline is exactly when ReadyToAdvance turns true without a command.
  EXPECT_FALSE(core_->ReadyToAdvance(core_->NextDeadline() - 1ns));
  EXPECT_TRUE(core_->ReadyToAdvance(core_->NextDeadline()));
  core_->Advance(t0_ + 500ms);
  EXPECT_EQ(core_->NextDeadline(), Clock::time_point::max());  // until state(1) is published
  core_->MarkPublished(t0_ + 600ms);
  EXPECT_EQ(core_->NextDeadline(), t0_ + 1100ms);
}

TEST_F(GatewayTest, NoDeadlineOnceFinished) {
  core_->OnGoal(Goal(0, true));
  core_->MarkPublished(t0_);
  ASSERT_TRUE(core_->finished());
  EXPECT_EQ(core_->NextDeadline(), Clock::time_point::max());
}

TEST(DroneGatewayRealTime, TicksOnAbsoluteDeadlines) {
  DroneGatewayConfig config;
  config.mode = TimingMode::kRealTime;
  config.dt_s = 0.02;
  DroneGatewayCore core(config, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(core.NextDeadline(), Clock::time_point::max());
  core.MarkPublished(t0);
  EXPECT_EQ(core.NextDeadline(), t0 + 20ms);
  // A command does not advance early: only the tick does.
  core.OnCommand(Command(0), t0 + 1ms);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 19ms));
  EXPECT_TRUE(core.ReadyToAdvance(t0 + 20ms));
  // Flown 300 µs late: the next tick stays on the schedule (before: one period after the late one, a drift).
  core.Advance(t0 + 20300us);
  core.MarkPublished(t0 + 20400us);
  EXPECT_EQ(core.NextDeadline(), t0 + 40ms);
  // A tick that overran a whole period skips ahead; no burst of late steps follows.
  core.Advance(t0 + 65ms);
  core.MarkPublished(t0 + 65ms);
  EXPECT_EQ(core.NextDeadline(), t0 + 85ms);
  EXPECT_EQ(core.counters().missed_deadlines, 1u);  // step 1 had no command(1)
  EXPECT_EQ(core.counters().late_ticks, 1u);
}

// Before: every tick was scheduled one period after the (late) previous one, so a loop 0.3 ms late per step
// flew at 49.3 Hz instead of 50.
TEST(DroneGatewayRealTime, ALoopLateEveryStepStillFliesAtTheControlRate) {
  DroneGatewayConfig config;
  config.mode = TimingMode::kRealTime;
  config.dt_s = 0.02;
  config.failsafe_land_after_s = 0.0;
  DroneGatewayCore core(config, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  core.MarkPublished(t0);
  for (int k = 0; k < 3000; ++k) {  // a minute of flight
    const Clock::time_point tick = core.NextDeadline();
    core.Advance(tick + 300us);
    core.MarkPublished(tick + 400us);
  }
  EXPECT_EQ(core.NextDeadline(), t0 + 3001 * 20ms);
  EXPECT_EQ(core.counters().late_ticks, 0u);
}

// A backend on its own clock (a radio): command(k) goes to the drone when it arrives, once; the tick only moves on
// (or flies the fail-safe if no command came). Before, the setpoint went out at the next tick, right before the
// state was measured: it could not have acted yet, a whole period of delay the shield's model does not know.
TEST(DroneGatewayRealTime, ABackendThatAppliesOnArrivalGetsTheCommandWhenItArrivesAndOnlyOnce) {
  DroneGatewayConfig config;
  config.mode = TimingMode::kRealTime;
  config.dt_s = 0.02;
  auto owned = std::make_unique<LinearBackend>();
  LinearBackend* backend = owned.get();
  backend->applies_on_arrival_ = true;
  DroneGatewayCore core(config, std::move(owned));
  const Clock::time_point t0 = Clock::now();
  core.MarkPublished(t0);
  core.OnCommand(Command(0, 0.02), t0 + 2ms);
  ASSERT_EQ(backend->applied_.size(), 1u) << "not applied on arrival";
  EXPECT_EQ(backend->applied_[0], Command(0, 0.02).u);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 19ms));  // the tick still paces the steps
  core.OnCommand(Command(0, 0.03), t0 + 3ms);     // a repeat: refused, not applied
  EXPECT_EQ(backend->applied_.size(), 1u);
  core.Advance(t0 + 20ms);
  EXPECT_EQ(backend->applied_.size(), 1u) << "applied again at the tick";
  const loop::StateSample s1 = core.State();
  EXPECT_EQ(s1.seq, 1u);
  EXPECT_EQ(s1.applied, Command(0, 0.02).u);
  EXPECT_EQ(s1.applied_source, loop::CommandSource::kPolicy);
  EXPECT_EQ(core.counters().applied_commands, 1u);
  EXPECT_EQ(core.counters().failsafes, 0u);
  // No command for step 1: the fail-safe flies at the tick.
  core.MarkPublished(t0 + 20ms);
  core.Advance(t0 + 40ms);
  ASSERT_EQ(backend->applied_.size(), 2u);
  EXPECT_EQ(core.State().applied_source, loop::CommandSource::kFailsafe);
  EXPECT_EQ(core.counters().failsafes, 1u);
  // Landing: commands are no longer applied, on arrival or otherwise.
  core.MarkPublished(t0 + 40ms);
  core.BeginLanding("stop requested");
  core.OnCommand(Command(2), t0 + 42ms);
  EXPECT_EQ(backend->applied_.size(), 2u);
  core.Advance(t0 + 60ms);
  EXPECT_EQ(backend->applied_.size(), 3u);
  EXPECT_EQ(core.counters().landing_steps, 1u);
}

struct LockedFlight {
  std::unique_ptr<DroneGatewayCore> core;
  std::vector<Clock::duration> offsets;  ///< each tick's offset after the latest state's arrival
};

// Flies `ticks` real-time steps of a drone whose states arrive once a period at `phase` after t0 (its own
// clock), each tick right at its deadline.
LockedFlight FlyAgainstStates(bool lock, Clock::duration phase, int ticks) {
  DroneGatewayConfig config;
  config.mode = TimingMode::kRealTime;
  config.dt_s = 0.02;
  config.max_steps = 0;
  auto owned = std::make_unique<LinearBackend>();
  LinearBackend* backend = owned.get();
  backend->locks_tick_ = lock;
  auto core = std::make_unique<DroneGatewayCore>(config, std::move(owned));
  const Clock::time_point t0 = Clock::now();
  const auto latest_state_before = [&](Clock::time_point t) {
    const auto n = (t - t0 - phase) / Clock::duration(20ms);  // states at t0 + phase + n·20 ms
    return t0 + phase + n * Clock::duration(20ms);
  };
  std::vector<Clock::duration> offsets;
  backend->state_received_at_ = latest_state_before(t0 + 20ms);
  core->MarkPublished(t0);
  core->OnCommand(Command(0), t0 + 1ms);
  for (int k = 0; k < ticks; ++k) {
    const Clock::time_point tick = core->NextDeadline();
    backend->state_received_at_ = latest_state_before(tick);
    offsets.push_back(tick - *backend->state_received_at_);
    core->Advance(tick);
    core->MarkPublished(tick);
    core->OnCommand(Command(core->step()), tick + 1ms);  // the shield answers: no fail-safe, no landing
  }
  return LockedFlight{std::move(core), std::move(offsets)};
}

// Locked to the drone's states, the tick settles 2 ms after each arrival from any phase, within a few ticks, and
// the state it publishes is then 2 ms old instead of up to a period. Free, it keeps the phase of state(0).
TEST(DroneGatewayRealTime, ATickLockedToTheStatesSettlesJustAfterEachArrival) {
  for (const auto phase : {1ms, 5ms, 10ms, 15ms, 19ms}) {
    const auto locked = FlyAgainstStates(true, phase, 20).offsets;
    for (size_t k = 10; k < locked.size(); ++k) {
      EXPECT_LE(std::chrono::abs(locked[k] - Clock::duration(2ms)), Clock::duration(50us)) << "phase " << phase.count() << " ms, tick " << k;
    }
    const auto free = FlyAgainstStates(false, phase, 20).offsets;
    for (size_t k = 1; k < free.size(); ++k) EXPECT_EQ(free[k], free[0]) << "the free tick moved";
  }
}

// The lock moves a tick by at most a quarter period, and the average rate stays the control rate.
TEST(DroneGatewayRealTime, ALockedTickMovesAtMostAQuarterPeriodAndKeepsTheRate) {
  const auto flight = FlyAgainstStates(true, 12ms, 200);  // the worst start: half a period from the target
  const DroneGatewayCore* core = flight.core.get();
  EXPECT_GE(core->tick_interval_ms().Percentile(0), 15.0 - 1e-6);
  EXPECT_LE(core->tick_interval_ms().Max(), 25.0 + 1e-6);
  EXPECT_NEAR(core->tick_interval_ms().Percentile(50), 20.0, 1e-6);
  EXPECT_EQ(core->counters().late_ticks, 0u);
}

// The state's age at publication is measured where the backend says when its state arrived.
TEST(DroneGatewayRealTime, TheStateAgeIsMeasuredFromTheBackendsArrivalTime) {
  // Ticks at 20 ms multiples, states 7 ms after them: 13 ms old when free, 2 ms when locked.
  EXPECT_NEAR(FlyAgainstStates(false, 7ms, 50).core->state_age_ms().Percentile(50), 13.0, 1e-6);
  EXPECT_NEAR(FlyAgainstStates(true, 7ms, 50).core->state_age_ms().Percentile(50), 2.0, 0.05);
}

TEST(DroneGatewayLockstep, ABackendThatAppliesOnArrivalIsAppliedAtTheStepInLockstep) {
  DroneGatewayConfig config;
  config.lockstep_command_timeout = 500ms;
  auto owned = std::make_unique<LinearBackend>();
  LinearBackend* backend = owned.get();
  backend->applies_on_arrival_ = true;  // real time only: lockstep applies when it advances
  DroneGatewayCore core(config, std::move(owned));
  const Clock::time_point t0 = Clock::now();
  core.MarkPublished(t0);
  core.OnCommand(Command(0), t0 + 1ms);
  EXPECT_TRUE(backend->applied_.empty());
  core.Advance(t0 + 1ms);
  EXPECT_EQ(backend->applied_.size(), 1u);
}

const WriterId kMission{1, 2, 3};
const WriterId kIntruder{9, 9, 9};

// Before: any participant could end the flight with a plan_complete goal.
TEST_F(GatewayTest, OnlyTheMissionsWriterEndsThePlan) {
  core_->OnGoal(Goal(0, false), kMission);
  core_->OnGoal(Goal(1, true), kIntruder);
  EXPECT_FALSE(core_->finished());
  EXPECT_EQ(core_->rejections().count("goal"), 1u);
  for (uint64_t k = 0; k < 3; ++k) {
    core_->OnGoal(Goal(k + 1, false), kMission);
    core_->MarkPublished(t0_);
    core_->OnCommand(Command(k), t0_);
    core_->Advance(t0_);
  }
  EXPECT_FALSE(core_->finished());
  core_->OnGoal(Goal(4, true), kMission);
  core_->MarkPublished(t0_);
  core_->OnCommand(Command(3), t0_);
  core_->Advance(t0_);
  EXPECT_EQ(core_->finish_reason(), "plan_complete");
}

TEST(DroneGatewayGoals, ARestartedMissionTakesOverOnceTheOldOneFellSilent) {
  DroneGatewayConfig config;
  config.goal_writer_silence_steps = 5;
  config.lockstep_command_timeout = 500ms;
  DroneGatewayCore core(config, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  core.OnGoal(Goal(0, false), kMission);
  for (uint64_t k = 0; k < 6; ++k) {
    core.OnGoal(Goal(k + 1, false), kIntruder);  // refused while the mission was heard within 5 steps
    core.MarkPublished(t0);
    core.OnCommand(Command(k), t0);
    core.Advance(t0);
  }
  EXPECT_EQ(core.rejections().count("goal"), 5u);
  core.OnGoal(Goal(7, false), kIntruder);  // silent for 6 steps: the new writer is the mission now
  EXPECT_EQ(core.rejections().count("goal"), 5u);
}

// A mission killed and restarted in lockstep: the new mission's goals are refused for goal_writer_silence_steps,
// but its goal(k+1) still paces the step, or each of those steps waited the command timeout (50 × 2 s measured
// in the chaos test) for goals the dead mission would never send.
TEST(DroneGatewayGoals, ARestartedMissionsGoalsPaceTheLockstepDuringTheTakeover) {
  DroneGatewayConfig config;
  config.lockstep_wait_for_goal = true;
  config.goal_writer_silence_steps = 5;
  config.lockstep_command_timeout = 500ms;
  DroneGatewayCore core(config, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  core.OnGoal(Goal(1, false), kMission);
  core.MarkPublished(t0);
  core.OnCommand(Command(0), t0);
  ASSERT_TRUE(core.ReadyToAdvance(t0));
  core.Advance(t0);
  // Step 1: the mission is dead; without any goal(2) the step waits for the command timeout.
  core.MarkPublished(t0);
  core.OnCommand(Command(1), t0);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 100ms));
  core.OnGoal(Goal(2, false), kIntruder);  // the restarted mission's answer: refused, but it paces the step
  EXPECT_EQ(core.rejections().count("goal"), 1u);
  EXPECT_TRUE(core.ReadyToAdvance(t0 + 100ms));
  core.Advance(t0 + 100ms);
  // The pacing is per step: at step 2 nothing has come yet.
  core.MarkPublished(t0 + 100ms);
  core.OnCommand(Command(2), t0 + 100ms);
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 200ms));
  core.OnGoal(Goal(4, true), kIntruder);  // not goal(k+1): no pacing, and never the plan's end
  EXPECT_FALSE(core.ReadyToAdvance(t0 + 200ms));
  EXPECT_TRUE(core.ReadyToAdvance(t0 + 600ms));
  core.Advance(t0 + 600ms);
  EXPECT_NE(core.finish_reason(), "plan_complete");
}

// A dead verifier (no command for 2 s) used to leave the drone in its fail-safe hold forever.
TEST(DroneGatewayLanding, LandsAfterTheFailsafeTimeAndDisarms) {
  DroneGatewayConfig config;
  config.failsafe_land_after_s = 0.1;  // 5 steps
  config.lockstep_command_timeout = 500ms;
  config.landing_speed_mps = 0.25;
  config.landing_altitude_m = 0.03;
  auto backend = std::make_unique<LinearBackend>();
  LinearBackend* drone = backend.get();
  DroneGatewayCore core(config, std::move(backend));
  Clock::time_point t = Clock::now();
  for (int k = 0; k < 5; ++k) {
    core.MarkPublished(t);
    t += 500ms;
    ASSERT_TRUE(core.ReadyToAdvance(t));
    core.Advance(t);
  }
  ASSERT_TRUE(core.landing());
  // Landing: lockstep waits for no command, and commands are no longer applied.
  double previous_z = drone->Measure().x(2);
  int steps = 0;
  while (!core.finished() && steps < 2000) {
    core.MarkPublished(t);
    core.OnCommand(Command(core.step(), 0.3), t);
    ASSERT_TRUE(core.ReadyToAdvance(t));
    core.Advance(t);
    EXPECT_EQ(core.State().applied_source, loop::CommandSource::kFailsafe);
    EXPECT_LE(drone->Measure().x(2), previous_z + 0.002);
    previous_z = drone->Measure().x(2);
    ++steps;
  }
  EXPECT_EQ(core.finish_reason(), "landed after 5 fail-safe steps");
  EXPECT_LE(drone->Measure().x(2), 0.03 + 0.02);
  // From 0.5 m at 0.25 m/s: about 1.9 s of descent, and the settling.
  EXPECT_GT(steps, 80);
  EXPECT_LT(steps, 400);
  EXPECT_EQ(core.counters().landing_steps, static_cast<uint64_t>(steps));
  EXPECT_EQ(core.counters().applied_commands, 0u);
}

TEST(DroneGatewayLanding, AStopRequestLandsInsteadOfExiting) {
  DroneGatewayCore core(DroneGatewayConfig{}, std::make_unique<LinearBackend>());
  const Clock::time_point t0 = Clock::now();
  core.MarkPublished(t0);
  core.OnCommand(Command(0), t0);
  core.Advance(t0);
  core.BeginLanding("stop requested");
  core.BeginLanding("again");  // idempotent
  int steps = 0;
  while (!core.finished() && steps < 1000) {
    core.MarkPublished(t0);
    core.Advance(t0);
    ++steps;
  }
  EXPECT_EQ(core.finish_reason(), "landed after stop requested");
}

TEST(DroneGatewayConfig, ValidatePreconditionsThrow) {
  DroneGatewayConfig config;
  config.dt_s = -1.0;
  EXPECT_THROW(DroneGatewayCore(config, std::make_unique<LinearBackend>()), std::invalid_argument);
  config = DroneGatewayConfig{};
  config.drone_id.clear();
  EXPECT_THROW(DroneGatewayCore(config, std::make_unique<LinearBackend>()), std::invalid_argument);
  config = DroneGatewayConfig{};
  config.lockstep_command_timeout = 0ms;
  EXPECT_THROW(DroneGatewayCore(config, std::make_unique<LinearBackend>()), std::invalid_argument);
  config = DroneGatewayConfig{};
  config.failsafe_land_after_s = -1.0;
  EXPECT_THROW(DroneGatewayCore(config, std::make_unique<LinearBackend>()), std::invalid_argument);
  config = DroneGatewayConfig{};
  config.landing_speed_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DroneGatewayCore(config, std::make_unique<LinearBackend>()), std::invalid_argument);
  EXPECT_THROW(DroneGatewayCore(DroneGatewayConfig{}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::drone_gateway
