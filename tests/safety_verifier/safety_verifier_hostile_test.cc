// Hostile but well-formed samples at the safety verifier (README "Security and faults"): a `world` without
// walls, zero-width or oversized bounds, a goal behind a wall, a seq of 2⁶³, a flood of proposals for future
// steps, and the backup's own verdict. Each case failed before the verifier defended against it.
#include "safety_verifier/safety_verifier_core.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "verifier_test_config.h"

namespace skyshield::safety_verifier {
namespace {

using namespace std::chrono_literals;

const std::vector<Eigen::Vector2d> kWallXy = {{-1.0, 2.0}, {1.0, 2.0}, {1.0, 2.2}, {-1.0, 2.2}};

SafetyVerifierConfig Config(TimingMode mode = TimingMode::kLockstep) { return testing::TestConfig(mode); }

SafetyVerifierConfig ConfigWithScenarioWall() {
  SafetyVerifierConfig c = Config();
  c.shield.obstacles.emplace_back(kWallXy, 0.0, 3.0);
  return c;
}

loop::WorldSample World(bool with_wall) {
  loop::WorldSample w;
  w.drone_id = "cf1";
  w.footprint_half_extents_m = with_wall ? Eigen::Vector3d(0.05, 0.05, 0.03) : Eigen::Vector3d::Zero();
  if (with_wall) {
    loop::PrismSample wall;
    wall.polygon_xy = kWallXy;
    wall.z_min_m = 0.0;
    wall.z_max_m = 3.0;
    w.obstacles.push_back(wall);
  }
  return w;
}

loop::StateSample State(uint64_t seq, double y = 0.0, double vy = 0.0) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.sim_time_s = 0.02 * static_cast<double>(seq);
  s.x << 0.0, y, 1.0, 0.0, vy, 0.0;
  return s;
}

loop::GoalSample Goal(uint64_t seq, double x = 0.0, double y = 0.0) {
  loop::GoalSample g;
  g.drone_id = "cf1";
  g.seq = seq;
  g.goal << x, y, 1.0, 0.0, 0.0, 0.0;
  return g;
}

loop::ProposalSample Proposal(uint64_t seq, double roll = 0.0, double pitch = 0.0) {
  loop::ProposalSample p;
  p.drone_id = "cf1";
  p.state_seq = seq;
  p.u << dynamics::QuadrotorParams{}.HoverThrustN(), roll, pitch;
  return p;
}

loop::BoundsSample Bounds(uint64_t seq, double pos, double vel) {
  loop::BoundsSample b;
  b.drone_id = "cf1";
  b.state_seq = seq;
  b.lower << -pos, -pos, -pos, -vel, -vel, -vel;
  b.upper = -b.lower;
  b.kind = loop::BoundsKind::kLearned;
  return b;
}

/// One lockstep step with every input present.
loop::CommandSample Step(SafetyVerifierCore& core, const loop::StateSample& state, const loop::ProposalSample& proposal,
                         const loop::BoundsSample& bounds) {
  const auto t = Clock::now();
  core.OnGoal(Goal(state.seq, state.x(0), state.x(1)));
  core.OnProposal(proposal);
  core.OnBounds(bounds);
  core.OnState(state, t);
  auto command = core.Poll(t);
  EXPECT_TRUE(command.has_value());
  return command.value_or(loop::CommandSample{});
}

// Before: the verifier replaced its obstacles with the world sample's, so an empty `world` removed every wall.
TEST(SafetyVerifierHostile, AWorldWithoutWallsRemovesNoneOfTheScenarios) {
  int obstacle_verdicts_that_only_the_wall_explains = 0;
  for (double y : {1.80, 1.85, 1.88, 1.90}) {
    for (double vy : {0.1, 0.3, 0.5}) {
      for (double roll : {-0.2, 0.0, 0.2}) {
        SafetyVerifierCore from_world(Config()), from_scenario(ConfigWithScenarioWall()), no_wall(Config());
        from_world.OnWorld(World(true));
        from_scenario.OnWorld(World(false));  // the hostile sample: no walls, no footprint
        no_wall.OnWorld(World(false));
        const auto state = State(0, y, vy);
        const auto a = Step(from_world, state, Proposal(0, roll), Bounds(0, 0.0005, 0.005));
        const auto b = Step(from_scenario, state, Proposal(0, roll), Bounds(0, 0.0005, 0.005));
        const auto c = Step(no_wall, state, Proposal(0, roll), Bounds(0, 0.0005, 0.005));
        EXPECT_EQ(b.safe, a.safe) << y << " " << vy << " " << roll;
        EXPECT_EQ(b.reason, a.reason) << y << " " << vy << " " << roll;
        if (a.reason.rfind("obstacle", 0) == 0 && c.safe) ++obstacle_verdicts_that_only_the_wall_explains;
      }
    }
  }
  // The sweep must contain cases the wall decides, or the comparison proves nothing.
  EXPECT_GT(obstacle_verdicts_that_only_the_wall_explains, 0);
}

// Before: zero-width bounds went to the shield as they were (a box of zero width proves almost anything), and
// bounds wider than the envelope too.
TEST(SafetyVerifierHostile, BoundsAreClippedIntoTheEnvelopeAndWidenedToTheFloor) {
  SafetyVerifierConfig config = Config();
  config.min_bounds_fraction = 0.05;
  SafetyVerifierCore core(config);
  core.OnWorld(World(true));
  Step(core, State(0), Proposal(0), Bounds(0, 0.0, 0.0));  // zero width
  const Eigen::VectorXd floor = 0.05 * config.worst_case.radius();
  EXPECT_TRUE(core.disturbance_box().radius().isApprox(floor, 1e-12)) << core.disturbance_box().radius().transpose();
  Step(core, State(1), Proposal(1), Bounds(1, 50.0, 50.0));  // far wider than the envelope
  EXPECT_TRUE(core.disturbance_box().lower().isApprox(config.worst_case.lower(), 1e-12));
  EXPECT_TRUE(core.disturbance_box().upper().isApprox(config.worst_case.upper(), 1e-12));
  Step(core, State(2), Proposal(2), Bounds(2, 0.001, 0.01));  // honest bounds pass unchanged
  EXPECT_DOUBLE_EQ(core.disturbance_box().radius()(4), 0.01);
  EXPECT_EQ(core.counters().bounds_clipped, 2u);
  // A box against the envelope's edge keeps the floor's width inside the envelope.
  loop::BoundsSample edge = Bounds(3, 0.0, 0.0);
  edge.lower(4) = edge.upper(4) = 0.03;
  Step(core, State(3), Proposal(3), edge);
  EXPECT_DOUBLE_EQ(core.disturbance_box().upper()(4), 0.03);
  EXPECT_NEAR(core.disturbance_box().lower()(4), 0.03 - 2.0 * floor(4), 1e-15);
}

// Before: any goal was steered to; a goal behind a wall led the backup into it.
TEST(SafetyVerifierHostile, AGoalBehindAWallIsNotSteeredTo) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  const auto t = Clock::now();
  core.OnGoal(Goal(0));
  core.OnGoal(Goal(1, 0.0, 3.0));  // behind the wall at y 2.0 … 2.2
  core.OnState(State(1), t);
  core.OnProposal(Proposal(1, 0.0, 0.35));  // unsafe: the backup flies
  core.OnBounds(Bounds(1, 0.0005, 0.005));
  const auto command = core.Poll(t);
  ASSERT_TRUE(command.has_value());
  EXPECT_EQ(command->source, loop::CommandSource::kBackup);
  // The backup holds the admitted goal (the drone's own position): no tilt toward y = 3.
  EXPECT_NEAR(command->u(1), 0.0, 1e-9);
  EXPECT_NEAR(command->u(2), 0.0, 1e-9);
  EXPECT_EQ(core.counters().goals_refused, 1u);
  EXPECT_EQ(core.rejections().count("goal"), 1u);
  // A goal in free space is admitted: the backup steers toward it.
  core.OnGoal(Goal(2, 0.5, 0.0));
  core.OnState(State(2), t);
  core.OnProposal(Proposal(2, 0.0, 0.35));
  core.OnBounds(Bounds(2, 0.0005, 0.005));
  const auto toward = core.Poll(t);
  ASSERT_TRUE(toward.has_value());
  EXPECT_GT(std::abs(toward->u(2)), 0.01);
  EXPECT_EQ(core.counters().goals_refused, 1u);
}

// Before: any participant's goal for step k replaced the mission's (the last one received won).
TEST(SafetyVerifierHostile, GoalsFromASecondWriterAreRefusedWhileTheMissionLives) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  const loop::WriterId mission{7}, intruder{8};
  const auto t = Clock::now();
  core.OnGoal(Goal(0), mission);
  core.OnGoal(Goal(1, 0.5, 0.0), intruder);  // in free space, so only the writer decides
  core.OnState(State(1), t);
  core.OnProposal(Proposal(1, 0.0, 0.35));
  core.OnBounds(Bounds(1, 0.0005, 0.005));
  const auto command = core.Poll(t + 300ms);
  ASSERT_TRUE(command.has_value());
  EXPECT_NEAR(command->u(2), 0.0, 1e-9);  // the backup holds the mission's goal
  EXPECT_EQ(core.rejections().count("goal"), 1u);
}

// A mission killed and restarted in lockstep: its goals are refused for goal_writer_silence_steps, but they still
// pace the decision (pacing only: the mission's goal stays in force). Before, each of those steps waited
// lockstep_wait for goals the dead mission would never send (50 × 1 s measured in the chaos test).
TEST(SafetyVerifierHostile, ARestartedMissionsGoalsPaceTheLockstepButAreNotUsed) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  const loop::WriterId mission{7}, restarted{8};
  const auto t = Clock::now();
  core.OnGoal(Goal(0), mission);
  core.OnState(State(1), t);
  core.OnProposal(Proposal(1, 0.0, 0.35));
  core.OnBounds(Bounds(1, 0.0005, 0.005));
  EXPECT_FALSE(core.Poll(t).has_value());  // waits for the goal in force at 1
  core.OnGoal(Goal(1, 0.5, 0.0), restarted);
  const auto command = core.Poll(t);  // at once, not after lockstep_wait
  ASSERT_TRUE(command.has_value());
  EXPECT_NEAR(command->u(2), 0.0, 1e-9);  // the backup holds the mission's goal
  EXPECT_EQ(core.counters().timeouts, 0u);
  // A refused goal far ahead paces nothing.
  core.OnGoal(Goal(50, 0.5, 0.0), restarted);
  core.OnState(State(2), t);
  core.OnProposal(Proposal(2, 0.0, 0.35));
  core.OnBounds(Bounds(2, 0.0005, 0.005));
  EXPECT_FALSE(core.Poll(t).has_value());
}

// Before: one state with seq 2⁶³ latched the gate and every real state after it was "stale".
TEST(SafetyVerifierHostile, AHugeSequenceNumberDoesNotLatchTheStateGate) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  for (uint64_t k = 0; k < 3; ++k) Step(core, State(k), Proposal(k), Bounds(k, 0.0005, 0.005));
  core.OnState(State(uint64_t{1} << 63), Clock::now());
  EXPECT_FALSE(core.Poll(Clock::now() + 1s).has_value());
  const auto next = Step(core, State(3), Proposal(3), Bounds(3, 0.0005, 0.005));
  EXPECT_EQ(next.state_seq, 3u);
  EXPECT_TRUE(next.safe);
  EXPECT_EQ(core.counters().commands, 4u);
}

// Before: proposals for far-future steps filled the 16-entry buffer and pushed the real proposal out.
TEST(SafetyVerifierHostile, AFloodOfFutureProposalsDoesNotPushOutTheRealOne) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  Step(core, State(0), Proposal(0), Bounds(0, 0.0005, 0.005));
  const auto t = Clock::now();
  core.OnGoal(Goal(1));
  core.OnProposal(Proposal(1));
  core.OnBounds(Bounds(1, 0.0005, 0.005));
  for (uint64_t k = 100; k < 200; ++k) {
    core.OnProposal(Proposal(k, 0.0, 0.35));
    core.OnBounds(Bounds(k, 0.0, 0.0));
  }
  core.OnState(State(1), t);
  const auto command = core.Poll(t);
  ASSERT_TRUE(command.has_value());
  EXPECT_TRUE(command->proposal_received);
  EXPECT_TRUE(command->safe);
  EXPECT_EQ(core.rejections().count("action_proposal"), 100u);
  EXPECT_EQ(core.rejections().count("disturbance_bounds"), 100u);
}

// The backup's own action is judged too: where nothing is proven safe the command says so.
TEST(SafetyVerifierHostile, ACommandSaysWhenNotEvenTheBackupIsProvenSafe) {
  SafetyVerifierCore core(Config());
  core.OnWorld(World(true));
  // Fast toward the wall 10 cm away: neither the proposal nor the backup can be proven.
  const auto doomed = Step(core, State(0, 1.85, 1.5), Proposal(0), Bounds(0, 0.0005, 0.005));
  EXPECT_FALSE(doomed.safe);
  EXPECT_NE(doomed.reason.find(kBackupUnprovenSuffix), std::string::npos) << doomed.reason;
  EXPECT_EQ(core.counters().backup_unproven, 1u);
  // At rest in open space the backup (hover) is provable: the reason is the proposal's alone.
  const auto fine = Step(core, State(1), Proposal(1, 0.0, 0.35), Bounds(1, 0.0005, 0.005));
  EXPECT_FALSE(fine.safe);
  EXPECT_EQ(fine.reason, "not_recoverable");
  EXPECT_EQ(core.counters().backup_unproven, 1u);
}

}  // namespace
}  // namespace skyshield::safety_verifier
