// The safety verifier's decision logic without DDS: waiting and deciding in lockstep and real time, fallbacks
// for missing proposals, missing or stale bounds and a missing world, and rejection of bad samples.
#include "safety_verifier/safety_verifier_core.h"

#include <limits>

#include <gtest/gtest.h>

#include "verifier_test_config.h"

namespace skyshield::safety_verifier {
namespace {

using namespace std::chrono_literals;

SafetyVerifierConfig Config(TimingMode mode = TimingMode::kLockstep) { return testing::TestConfig(mode); }

loop::WorldSample World() {
  loop::WorldSample w;
  w.drone_id = "cf1";
  w.footprint_half_extents_m = Eigen::Vector3d(0.05, 0.05, 0.03);
  loop::PrismSample wall;
  wall.polygon_xy = {{-1.0, 2.0}, {1.0, 2.0}, {1.0, 2.2}, {-1.0, 2.2}};
  wall.z_min_m = 0.0;
  wall.z_max_m = 3.0;
  w.obstacles.push_back(wall);
  return w;
}

loop::StateSample State(uint64_t seq) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.x << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  s.sim_time_s = 0.02 * static_cast<double>(seq);
  return s;
}

loop::GoalSample Goal(uint64_t seq) {
  loop::GoalSample g;
  g.drone_id = "cf1";
  g.seq = seq;
  g.goal << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  return g;
}

loop::ProposalSample Proposal(uint64_t seq, double pitch = 0.0) {
  loop::ProposalSample p;
  p.drone_id = "cf1";
  p.state_seq = seq;
  p.u << dynamics::QuadrotorParams{}.HoverThrustN(), 0.0, pitch;
  return p;
}

loop::BoundsSample Bounds(uint64_t seq, double vel = 0.005) {
  loop::BoundsSample b;
  b.drone_id = "cf1";
  b.state_seq = seq;
  b.lower << -0.0005, -0.0005, -0.0005, -vel, -vel, -vel;
  b.upper = -b.lower;
  b.kind = loop::BoundsKind::kLearned;
  return b;
}

class VerifierTest : public ::testing::Test {
 protected:
  VerifierTest() : core_(Config()) { core_.OnWorld(World()); }
  SafetyVerifierCore core_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(VerifierTest, LockstepWaitsForProposalBoundsAndGoalThenPassesASafeProposal) {
  core_.OnGoal(Goal(0));
  core_.OnState(State(0), t0_);
  EXPECT_FALSE(core_.Poll(t0_ + 1ms).has_value());
  core_.OnProposal(Proposal(0));
  EXPECT_FALSE(core_.Poll(t0_ + 2ms).has_value());  // bounds still missing
  core_.OnBounds(Bounds(0));
  const auto command = core_.Poll(t0_ + 3ms);
  ASSERT_TRUE(command.has_value());
  EXPECT_EQ(command->state_seq, 0u);
  EXPECT_TRUE(command->safe);
  EXPECT_EQ(command->source, loop::CommandSource::kPolicy);
  EXPECT_EQ(command->reason, "safe");
  EXPECT_EQ(command->bounds_kind, loop::BoundsKind::kLearned);
  EXPECT_TRUE(command->proposal_received);
  EXPECT_EQ(command->u, Proposal(0).u);
  EXPECT_GE(command->verify_time_us, 0.0);
  EXPECT_FALSE(core_.Poll(t0_ + 4ms).has_value());  // one command per state
}

TEST_F(VerifierTest, UnsafeProposalIsReplacedByTheBackup) {
  core_.OnGoal(Goal(0));
  core_.OnState(State(0), t0_);
  core_.OnProposal(Proposal(0, 0.35));
  core_.OnBounds(Bounds(0));
  const auto command = core_.Poll(t0_);
  ASSERT_TRUE(command.has_value());
  EXPECT_FALSE(command->safe);
  EXPECT_EQ(command->source, loop::CommandSource::kBackup);
  EXPECT_EQ(command->reason, "not_recoverable");
  EXPECT_GE(command->verdict_step, 1);
  EXPECT_EQ(core_.counters().replaced, 1u);
}

TEST_F(VerifierTest, MissingProposalTimesOutToTheBackupAndADeadPolicyIsNoLongerAwaited) {
  for (uint64_t k = 0; k < 5; ++k) {
    const auto t = t0_ + std::chrono::seconds(k);
    core_.OnGoal(Goal(k));
    core_.OnBounds(Bounds(k));
    core_.OnState(State(k), t);
    if (k < 3) {
      EXPECT_FALSE(core_.Poll(t + 1ms).has_value()) << k;  // still waiting
    }
    const auto command = core_.Poll(k < 3 ? t + 300ms : t);          // after the 3rd miss: no wait
    ASSERT_TRUE(command.has_value()) << k;
    EXPECT_EQ(command->reason, "no_proposal");
    EXPECT_EQ(command->source, loop::CommandSource::kBackup);
    EXPECT_FALSE(command->proposal_received);
  }
  EXPECT_EQ(core_.counters().timeouts, 3u);
  EXPECT_EQ(core_.counters().missing_proposals, 5u);
}

TEST_F(VerifierTest, StaleBoundsFallBackToTheWorstCase) {
  core_.OnBounds(Bounds(0, 0.001));
  for (uint64_t k = 0; k <= 8; ++k) {
    const auto t = t0_ + std::chrono::seconds(k);
    core_.OnGoal(Goal(k));
    core_.OnProposal(Proposal(k));
    core_.OnState(State(k), t);
    const auto command = core_.Poll(t + 300ms);
    ASSERT_TRUE(command.has_value());
    // Bounds of step 0 serve up to step 0 + staleness (5); then the worst case is used.
    EXPECT_EQ(command->bounds_kind, k <= 5 ? loop::BoundsKind::kLearned : loop::BoundsKind::kWorstCase) << k;
  }
  EXPECT_EQ(core_.counters().worst_case_fallbacks, 3u);
}

TEST(SafetyVerifierCore, WithoutAWorldNothingIsProvenSafe) {
  SafetyVerifierCore core(Config());
  const auto t = Clock::now();
  core.OnGoal(Goal(0));
  core.OnState(State(0), t);
  core.OnProposal(Proposal(0));
  core.OnBounds(Bounds(0));
  const auto command = core.Poll(t + 300ms);
  ASSERT_TRUE(command.has_value());
  EXPECT_FALSE(command->safe);
  EXPECT_EQ(command->reason, "no_world");
  EXPECT_EQ(command->source, loop::CommandSource::kBackup);
}

TEST(SafetyVerifierCore, RealTimeDecidesAfterTheDelayWithWhatIsThere) {
  SafetyVerifierCore core(Config(TimingMode::kRealTime));
  core.OnWorld(World());
  const auto t = Clock::now();
  core.OnGoal(Goal(0));
  core.OnState(State(0), t);
  core.OnProposal(Proposal(0));
  EXPECT_FALSE(core.Poll(t + 1ms).has_value());
  const auto command = core.Poll(t + 6ms);
  ASSERT_TRUE(command.has_value());
  EXPECT_EQ(command->bounds_kind, loop::BoundsKind::kWorstCase);
}

TEST_F(VerifierTest, BadSamplesAreRejectedAndCounted) {
  loop::StateSample wrong_drone = State(0);
  wrong_drone.drone_id = "cf9";
  core_.OnState(wrong_drone, t0_);
  loop::StateSample nan_state = State(1);
  nan_state.x(2) = std::numeric_limits<double>::quiet_NaN();
  core_.OnState(nan_state, t0_);
  core_.OnState(State(5), t0_);
  core_.OnState(State(5), t0_);  // repeated
  core_.OnState(State(4), t0_);  // stale
  loop::BoundsSample inverted = Bounds(5);
  std::swap(inverted.lower, inverted.upper);
  core_.OnBounds(inverted);
  loop::ProposalSample nan_proposal = Proposal(5);
  nan_proposal.u(0) = std::numeric_limits<double>::infinity();
  core_.OnProposal(nan_proposal);
  loop::ProposalSample negative_loss = Proposal(5);
  negative_loss.training_loss = -1.0;
  core_.OnProposal(negative_loss);
  loop::ProposalSample nan_loss = Proposal(5);
  nan_loss.training_loss = std::numeric_limits<double>::quiet_NaN();
  core_.OnProposal(nan_loss);
  core_.OnProposal(Proposal(5));
  core_.OnProposal(Proposal(5));  // replayed
  loop::WorldSample bad_world = World();
  bad_world.obstacles[0].polygon_xy = {{0, 0}, {1, 0}, {2, 0}};  // degenerate
  core_.OnWorld(bad_world);
  EXPECT_EQ(core_.rejections().count("state"), 4u);
  EXPECT_EQ(core_.rejections().count("disturbance_bounds"), 1u);
  EXPECT_EQ(core_.rejections().count("action_proposal"), 4u);
  EXPECT_EQ(core_.rejections().count("world"), 1u);
  EXPECT_TRUE(core_.has_world());  // the good world is kept
  EXPECT_EQ(core_.counters().states, 1u);
}

TEST(SafetyVerifierConfig, ValidatePreconditionsThrow) {
  SafetyVerifierConfig c = Config();
  c.dt_s = 0.0;
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
  c = Config();
  c.worst_case = zonotope::Box(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
  c = Config();
  c.lockstep_wait = 0ms;
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
  c = Config();
  c.dead_after_missing_steps = 0;
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
  c = Config();
  c.drone_id.clear();
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
  c = Config();
  c.shield.horizon_steps = 0;
  EXPECT_THROW(SafetyVerifierCore{c}, std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::safety_verifier
