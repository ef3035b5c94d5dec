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

  std::vector<dynamics::Input> applied_;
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

TEST(DroneGatewayRealTime, TicksOnePeriodAfterThePreviousStep) {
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
  // Flown 300 µs late: step 1 still gets a whole period.
  core.Advance(t0 + 20300us);
  core.MarkPublished(t0 + 20400us);
  EXPECT_EQ(core.NextDeadline(), t0 + 40300us);
  // A tick that overran a whole period delays the schedule; no burst of late steps follows.
  core.Advance(t0 + 65ms);
  core.MarkPublished(t0 + 65ms);
  EXPECT_EQ(core.NextDeadline(), t0 + 85ms);
  EXPECT_EQ(core.counters().missed_deadlines, 1u);  // step 1 had no command(1)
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
  EXPECT_THROW(DroneGatewayCore(DroneGatewayConfig{}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::drone_gateway
