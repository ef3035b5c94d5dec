// The policy service's logic without DDS: which state and goal a proposal answers, lockstep waiting for the
// goal, training only on the steps the shield let through (compared step by step with a bare
// LearningController fed the same data), rejection of bad samples, and checkpoints through the core.
#include "policy/policy_core.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "learning/policy_checkpoint.h"

namespace skyshield::policy {
namespace {

using namespace std::chrono_literals;

PolicyConfig Config(TimingMode mode = TimingMode::kLockstep) {
  PolicyConfig c;
  c.drone_id = "cf1";
  c.mode = mode;
  c.lockstep_goal_wait = std::chrono::milliseconds(100);
  c.learner.policy = learning::GaussianMlpConfig::ForInputBox(c.quadrotor.HoverInput(), c.quadrotor.InputLower(),
                                                               c.quadrotor.InputUpper());
  c.learner.policy.hidden_sizes = {16, 16};
  c.learner.policy.initial_log_std = learning::Input::Constant(-2.0);  // visible exploration
  return c;
}

loop::StateSample State(uint64_t seq, double y = 0.0) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.sim_time_s = 0.02 * static_cast<double>(seq);
  s.x << 0.01 * static_cast<double>(seq), y, 1.0, 0.02, -0.01, 0.0;
  s.applied_source = seq == 0 ? loop::CommandSource::kNone : loop::CommandSource::kPolicy;
  return s;
}

loop::GoalSample Goal(uint64_t seq, double y) {
  loop::GoalSample g;
  g.drone_id = "cf1";
  g.seq = seq;
  g.goal << 0.0, y, 1.0, 0.0, 0.0, 0.0;
  return g;
}

loop::CommandSample Command(const loop::ProposalSample& proposal, loop::CommandSource source) {
  loop::CommandSample c;
  c.drone_id = "cf1";
  c.state_seq = proposal.state_seq;
  c.source = source;
  c.safe = source == loop::CommandSource::kPolicy;
  c.u = source == loop::CommandSource::kPolicy ? proposal.u : dynamics::QuadrotorParams{}.HoverInput();
  return c;
}

std::string TempPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "policy_core_test_" + name;
  std::remove(path.c_str());
  return path;
}

// Feeds state(seq) with a final goal and returns the proposal.
loop::ProposalSample ProposeAt(PolicyCore& core, uint64_t seq, double goal_y, Clock::time_point t) {
  core.OnGoal(Goal(seq, goal_y));
  core.OnState(State(seq), t);
  auto proposal = core.Poll(t);
  EXPECT_TRUE(proposal.has_value()) << seq;
  return proposal.value_or(loop::ProposalSample{});
}

class PolicyTest : public ::testing::Test {
 protected:
  PolicyTest() : core_(Config()), reference_(Config().learner) {}
  PolicyCore core_;
  learning::LearningController reference_;  // the same controller, driven by hand
  Clock::time_point t0_ = Clock::now();
};

TEST_F(PolicyTest, ProposesForTheStatesSeqAtTheGoalInForce) {
  core_.OnGoal(Goal(3, 0.5));
  core_.OnGoal(Goal(5, 0.9));  // from step 5 on; final for step 4 too
  core_.OnState(State(4), t0_);
  const auto proposal = core_.Poll(t0_);
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->state_seq, 4u);
  EXPECT_EQ(proposal->drone_id, "cf1");
  EXPECT_EQ(proposal->policy_version, 0u);
  EXPECT_EQ(proposal->training_loss, 0.0);  // no training step yet: 0, not NaN (samples are finite)
  // Goal 3 is in force at step 4 (the newest with seq <= 4), not goal 5.
  const learning::ActionProposal expected = reference_.Propose(State(4).x, Goal(3, 0.5).goal);
  EXPECT_EQ(proposal->u, expected.action);
  EXPECT_FALSE(core_.Poll(t0_ + 1ms).has_value());  // one proposal per state
  EXPECT_EQ(core_.counters().proposals, 1u);
  EXPECT_EQ(core_.counters().goal_timeouts, 0u);
  EXPECT_EQ(core_.propose_time_us().total_count(), 1u);
}

TEST_F(PolicyTest, LockstepWaitsForTheGoalOfTheStepThenTimesOutToTheNewest) {
  core_.OnGoal(Goal(0, 0.0));
  core_.OnState(State(1), t0_);
  EXPECT_FALSE(core_.Poll(t0_ + 1ms).has_value());  // goal 1 not yet seen: goal at step 1 not final
  EXPECT_EQ(core_.NextDeadline(), t0_ + 100ms);
  core_.OnGoal(Goal(1, 0.1));
  auto proposal = core_.Poll(t0_ + 2ms);
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->u, reference_.Propose(State(1).x, Goal(1, 0.1).goal).action);
  EXPECT_EQ(core_.NextDeadline(), Clock::time_point::max());

  // No goal 2: wait the full 100 ms, then use goal 1, counting the timeout.
  const auto t2 = t0_ + 1s;
  core_.OnState(State(2), t2);
  EXPECT_FALSE(core_.Poll(t2 + 99ms).has_value());
  proposal = core_.Poll(t2 + 100ms);
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->state_seq, 2u);
  EXPECT_EQ(proposal->u, reference_.Propose(State(2).x, Goal(1, 0.1).goal).action);
  EXPECT_EQ(core_.counters().goal_timeouts, 1u);
}

TEST(PolicyCore, RealTimeProposesAtOnceWithTheNewestGoal) {
  PolicyCore core(Config(TimingMode::kRealTime));
  learning::LearningController reference(Config().learner);
  const auto t = Clock::now();
  core.OnGoal(Goal(0, 0.2));
  core.OnState(State(3), t);
  const auto proposal = core.Poll(t);
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->u, reference.Propose(State(3).x, Goal(0, 0.2).goal).action);
  EXPECT_EQ(core.counters().goal_timeouts, 0u);
}

TEST_F(PolicyTest, WithoutAnyGoalTheErrorIsToTheHoverAtTheCurrentPosition) {
  core_.OnState(State(0), t0_);
  const auto proposal = core_.Poll(t0_ + 100ms);
  ASSERT_TRUE(proposal.has_value());
  dynamics::State hover = State(0).x;
  hover.tail<3>().setZero();
  EXPECT_EQ(proposal->u, reference_.Propose(State(0).x, hover).action);
  EXPECT_EQ(core_.counters().without_goal, 1u);
  EXPECT_EQ(core_.counters().goal_timeouts, 1u);
  EXPECT_FALSE(core_.has_goal());
}

TEST_F(PolicyTest, TrainsOnlyWhenTheProposalWasAppliedWithTheLqrTeacher) {
  // Step 0: the shield let the proposal through → one training step, as the reference takes it.
  const loop::ProposalSample p0 = ProposeAt(core_, 0, 0.1, t0_);
  const learning::ActionProposal r0 = reference_.Propose(State(0).x, Goal(0, 0.1).goal);
  ASSERT_EQ(p0.u, r0.action);
  const Eigen::VectorXd before = core_.learner().policy().parameters();
  core_.OnCommand(Command(p0, loop::CommandSource::kPolicy));
  ASSERT_TRUE(reference_.Learn(r0, core_.teacher().Command(State(0).x, Goal(0, 0.1).goal), true));
  EXPECT_NE(core_.learner().policy().parameters(), before);
  EXPECT_EQ(core_.learner().policy().parameters(), reference_.policy().parameters());
  EXPECT_EQ(core_.counters().trained, 1u);
  EXPECT_EQ(core_.learner().trained_steps(), 1);

  // Step 1: replaced by the backup → no training, a skipped step; the version counts training steps.
  const loop::ProposalSample p1 = ProposeAt(core_, 1, 0.1, t0_ + 1s);
  EXPECT_EQ(p1.policy_version, 1u);
  EXPECT_EQ(p1.skipped_training_steps, 0u);
  EXPECT_GT(p1.training_loss, 0.0);
  EXPECT_EQ(p1.training_loss, core_.learner().last_loss());
  const learning::ActionProposal r1 = reference_.Propose(State(1).x, Goal(1, 0.1).goal);
  ASSERT_EQ(p1.u, r1.action);
  const Eigen::VectorXd trained = core_.learner().policy().parameters();
  core_.OnCommand(Command(p1, loop::CommandSource::kBackup));
  EXPECT_EQ(core_.learner().policy().parameters(), trained);
  EXPECT_EQ(core_.counters().skipped, 1u);
  EXPECT_EQ(core_.learner().skipped_steps(), 1);

  // Step 2: the gateway's fail-safe is not the policy either.
  const loop::ProposalSample p2 = ProposeAt(core_, 2, 0.1, t0_ + 2s);
  core_.OnCommand(Command(p2, loop::CommandSource::kFailsafe));
  EXPECT_EQ(core_.learner().policy().parameters(), trained);
  EXPECT_EQ(core_.counters().skipped, 2u);
  EXPECT_EQ(core_.counters().trained, 1u);
  const loop::ProposalSample p3 = ProposeAt(core_, 3, 0.1, t0_ + 3s);
  EXPECT_EQ(p3.policy_version, 1u);
  EXPECT_EQ(p3.skipped_training_steps, 2u);
  EXPECT_EQ(core_.rejections().total(), 0u);
}

TEST_F(PolicyTest, TheTeacherIsTheClippedLqrBackupAction) {
  // Far from the goal the LQR saturates; the teacher is the action the backup would apply, inside U.
  const dynamics::State x = State(0).x;
  dynamics::State far_goal = Goal(0, 3.0).goal;
  const dynamics::Input teacher = core_.teacher().Command(x, far_goal);
  const Eigen::Vector3d unclipped = core_.teacher().UnclippedDeviationInput(x, far_goal);
  EXPECT_GT(unclipped.cwiseAbs().maxCoeff(), dynamics::QuadrotorParams{}.max_tilt_rad);
  EXPECT_TRUE((teacher.array() <= dynamics::QuadrotorParams{}.InputUpper().array()).all());
  EXPECT_TRUE((teacher.array() >= dynamics::QuadrotorParams{}.InputLower().array()).all());

  const loop::ProposalSample p = ProposeAt(core_, 0, 3.0, t0_);
  const learning::ActionProposal r = reference_.Propose(x, far_goal);
  core_.OnCommand(Command(p, loop::CommandSource::kPolicy));
  reference_.Learn(r, teacher, true);
  EXPECT_EQ(core_.learner().policy().parameters(), reference_.policy().parameters());
}

TEST_F(PolicyTest, RejectsCommandsThatDoNotAnswerAnOutstandingProposal) {
  const loop::ProposalSample p = ProposeAt(core_, 0, 0.1, t0_);
  const Eigen::VectorXd before = core_.learner().policy().parameters();
  uint64_t expected = 0;

  loop::CommandSample wrong_drone = Command(p, loop::CommandSource::kPolicy);
  wrong_drone.drone_id = "cf2";
  core_.OnCommand(wrong_drone);
  EXPECT_EQ(core_.rejections().count("command"), ++expected);

  loop::CommandSample unknown = Command(p, loop::CommandSource::kPolicy);
  unknown.state_seq = 7;  // never proposed
  core_.OnCommand(unknown);
  EXPECT_EQ(core_.rejections().count("command"), ++expected);

  loop::CommandSample non_finite = Command(p, loop::CommandSource::kPolicy);
  non_finite.u(1) = std::numeric_limits<double>::quiet_NaN();
  core_.OnCommand(non_finite);
  EXPECT_EQ(core_.rejections().count("command"), ++expected);

  loop::CommandSample outside_u = Command(p, loop::CommandSource::kBackup);
  outside_u.u(2) = 1.0;  // rad, beyond max tilt
  core_.OnCommand(outside_u);
  EXPECT_EQ(core_.rejections().count("command"), ++expected);

  loop::CommandSample no_source = Command(p, loop::CommandSource::kNone);
  core_.OnCommand(no_source);
  EXPECT_EQ(core_.rejections().count("command"), ++expected);
  EXPECT_EQ(core_.learner().policy().parameters(), before);
  EXPECT_EQ(core_.counters().trained + core_.counters().skipped, 0u);

  // The genuine answer trains once; a duplicate of it finds no outstanding proposal.
  core_.OnCommand(Command(p, loop::CommandSource::kPolicy));
  EXPECT_EQ(core_.counters().trained, 1u);
  core_.OnCommand(Command(p, loop::CommandSource::kPolicy));
  EXPECT_EQ(core_.rejections().count("command"), ++expected);
  EXPECT_EQ(core_.counters().trained, 1u);
}

TEST_F(PolicyTest, APolicyCommandThatIsNotTheProposalIsNotLearnedFrom) {
  const loop::ProposalSample p = ProposeAt(core_, 0, 0.1, t0_);
  const Eigen::VectorXd before = core_.learner().policy().parameters();
  loop::CommandSample altered = Command(p, loop::CommandSource::kPolicy);
  altered.u(0) += 0.01;
  core_.OnCommand(altered);
  EXPECT_EQ(core_.rejections().count("command"), 1u);
  EXPECT_EQ(core_.learner().policy().parameters(), before);
  EXPECT_EQ(core_.counters().trained + core_.counters().skipped, 0u);
}

TEST_F(PolicyTest, ProposalsNeverAnsweredAreCountedWhenALaterOneIs) {
  ProposeAt(core_, 0, 0.1, t0_);
  for (uint64_t k = 1; k <= 2; ++k) {
    const auto t = t0_ + std::chrono::seconds(k);
    core_.OnGoal(Goal(k, 0.1));
    core_.OnState(State(k), t);
    EXPECT_FALSE(core_.Poll(t).has_value()) << "lockstep waits for the verdict on proposal " << k - 1;
    ASSERT_TRUE(core_.Poll(t + 150ms).has_value());  // … until the wait expires
  }
  EXPECT_EQ(core_.counters().command_timeouts, 2u);
  // Answering the newest proposal leaves the two older ones unanswered for good.
  core_.OnGoal(Goal(3, 0.1));
  core_.OnState(State(3), t0_ + 10s);
  const auto p3 = core_.Poll(t0_ + 11s);
  ASSERT_TRUE(p3.has_value());
  core_.OnCommand(Command(*p3, loop::CommandSource::kBackup));
  EXPECT_EQ(core_.counters().unanswered_proposals, 3u);
  EXPECT_EQ(core_.counters().skipped, 1u);
}

TEST_F(PolicyTest, LockstepProposesOnlyAfterLearningFromThePreviousVerdict) {
  // command(0) and state(1) come from different writers: whichever arrives first, proposal(1) is made with
  // the weights after training on step 0.
  const loop::ProposalSample p0 = ProposeAt(core_, 0, 0.1, t0_);
  core_.OnGoal(Goal(1, 0.1));
  core_.OnState(State(1), t0_ + 1ms);
  EXPECT_FALSE(core_.Poll(t0_ + 2ms).has_value());
  core_.OnCommand(Command(p0, loop::CommandSource::kPolicy));
  const auto p1 = core_.Poll(t0_ + 3ms);
  ASSERT_TRUE(p1.has_value());
  EXPECT_EQ(p1->policy_version, 1u);  // trained once before proposing
  EXPECT_EQ(core_.counters().command_timeouts, 0u);
}

TEST_F(PolicyTest, RejectsBadStatesAndGoals) {
  core_.OnGoal(Goal(0, 0.0));
  loop::StateSample wrong_drone = State(0);
  wrong_drone.drone_id = "cf2";
  core_.OnState(wrong_drone, t0_);
  loop::StateSample nan = State(0);
  nan.x(4) = std::numeric_limits<double>::quiet_NaN();
  core_.OnState(nan, t0_);
  loop::StateSample inf = State(0);
  inf.applied(0) = std::numeric_limits<double>::infinity();
  core_.OnState(inf, t0_);
  EXPECT_FALSE(core_.Poll(t0_ + 1s).has_value());
  EXPECT_EQ(core_.rejections().count("state"), 3u);
  EXPECT_EQ(core_.counters().states, 0u);

  ProposeAt(core_, 5, 0.0, t0_);
  core_.OnState(State(5), t0_);  // repeated
  core_.OnState(State(4), t0_);  // stale
  EXPECT_FALSE(core_.Poll(t0_ + 1s).has_value());
  EXPECT_EQ(core_.rejections().count("state"), 5u);
  EXPECT_EQ(core_.counters().proposals, 1u);

  loop::GoalSample bad_goal = Goal(6, 0.0);
  bad_goal.goal(0) = std::numeric_limits<double>::quiet_NaN();
  core_.OnGoal(bad_goal);
  loop::GoalSample other_drone = Goal(6, 0.0);
  other_drone.drone_id = "cf9";
  core_.OnGoal(other_drone);
  EXPECT_EQ(core_.rejections().count("goal"), 2u);
  core_.OnState(State(6), t0_ + 2s);
  EXPECT_FALSE(core_.Poll(t0_ + 2s + 1ms).has_value());  // neither rejected goal made step 6 final
}

TEST_F(PolicyTest, ANewerStateSupersedesOneStillWaitingForItsGoal) {
  core_.OnState(State(0), t0_);
  core_.OnState(State(1), t0_ + 20ms);
  core_.OnGoal(Goal(1, 0.0));
  const auto proposal = core_.Poll(t0_ + 21ms);
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->state_seq, 1u);
  EXPECT_EQ(core_.counters().superseded_states, 1u);
  EXPECT_FALSE(core_.Poll(t0_ + 1s).has_value());
}

// Trains `steps` steps, alternating applied and replaced proposals.
void Fly(PolicyCore& core, uint64_t first, int steps, Clock::time_point t) {
  for (int i = 0; i < steps; ++i) {
    const uint64_t k = first + static_cast<uint64_t>(i);
    const loop::ProposalSample p = ProposeAt(core, k, 0.1, t + std::chrono::seconds(k));
    core.OnCommand(Command(p, i % 3 == 2 ? loop::CommandSource::kBackup : loop::CommandSource::kPolicy));
  }
}

TEST(PolicyCore, CheckpointsPeriodicallyAndResumesWhereItStopped) {
  const std::string path = TempPath("resume.ckpt");
  PolicyConfig config = Config();
  config.checkpoint_path = path;
  config.checkpoint_every_trained_steps = 2;
  PolicyCore first(config);
  const auto t = Clock::now();
  Fly(first, 0, 3, t);  // trained, trained, skipped
  EXPECT_EQ(first.counters().checkpoints_written, 1u);
  Fly(first, 3, 2, t);  // trained (3rd), trained (4th: checkpoint)
  EXPECT_EQ(first.counters().checkpoints_written, 2u);
  first.WriteCheckpoint();
  EXPECT_EQ(first.counters().checkpoints_written, 3u);

  PolicyConfig resumed_config = Config();
  resumed_config.resume_path = path;
  PolicyCore resumed(resumed_config);
  EXPECT_EQ(resumed.learner().policy().parameters(), first.learner().policy().parameters());
  EXPECT_EQ(resumed.learner().trained_steps(), 4);
  EXPECT_EQ(resumed.learner().skipped_steps(), 1);
  // Same weights, optimizer and sampling RNG: the next steps are identical.
  const loop::ProposalSample a = ProposeAt(first, 10, 0.2, t);
  const loop::ProposalSample b = ProposeAt(resumed, 10, 0.2, t);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.policy_version, 4u);
  EXPECT_EQ(b.policy_version, 4u);
  first.OnCommand(Command(a, loop::CommandSource::kPolicy));
  resumed.OnCommand(Command(b, loop::CommandSource::kPolicy));
  EXPECT_EQ(resumed.learner().policy().parameters(), first.learner().policy().parameters());
  std::remove(path.c_str());
}

TEST(PolicyCore, ResumeRejectsACheckpointOfAnotherShapeOrAMissingFile) {
  const std::string path = TempPath("shape.ckpt");
  PolicyConfig config = Config();
  config.checkpoint_path = path;
  PolicyCore writer(config);
  writer.WriteCheckpoint();

  PolicyConfig other = Config();
  other.learner.policy.hidden_sizes = {8};
  other.resume_path = path;
  try {
    PolicyCore core(other);
    ADD_FAILURE() << "a checkpoint of [6, 16, 16, 3] was loaded into [6, 8, 3]";
  } catch (const learning::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("[6, 16, 16, 3]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[6, 8, 3]"), std::string::npos) << e.what();
  }
  PolicyConfig missing = Config();
  missing.resume_path = TempPath("does_not_exist.ckpt");
  EXPECT_THROW(PolicyCore core(missing), learning::CheckpointError);
  std::remove(path.c_str());
}

TEST(PolicyCore, APeriodicCheckpointThatCannotBeWrittenIsCountedNotThrown) {
  PolicyConfig config = Config();
  config.checkpoint_path = ::testing::TempDir() + "no_such_directory/policy.ckpt";
  config.checkpoint_every_trained_steps = 1;
  PolicyCore core(config);
  const auto t = Clock::now();
  const loop::ProposalSample p = ProposeAt(core, 0, 0.1, t);
  EXPECT_NO_THROW(core.OnCommand(Command(p, loop::CommandSource::kPolicy)));
  EXPECT_EQ(core.counters().trained, 1u);
  EXPECT_EQ(core.counters().checkpoint_failures, 1u);
  EXPECT_FALSE(core.last_checkpoint_error().empty());
  EXPECT_THROW(core.WriteCheckpoint(), learning::CheckpointError);
}

TEST(PolicyCore, WithoutACheckpointPathNothingIsWritten) {
  PolicyCore core(Config());
  EXPECT_NO_THROW(core.WriteCheckpoint());
  EXPECT_EQ(core.counters().checkpoints_written, 0u);
}

TEST(PolicyConfig, ValidateRejectsEachBadValue) {
  EXPECT_NO_THROW(Config().Validate());
  auto with = [](auto change) {
    PolicyConfig c = Config();
    change(c);
    return c;
  };
  EXPECT_THROW(with([](PolicyConfig& c) { c.quadrotor.mass_kg = -1.0; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.lqr.r_diag(0) = 0.0; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.learner.policy.hidden_sizes.clear(); }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.dt_s = 0.0; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.dt_s = std::numeric_limits<double>::quiet_NaN(); }).Validate(),
               std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.drone_id.clear(); }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.lockstep_goal_wait = 0ms; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.checkpoint_every_trained_steps = 0; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](PolicyConfig& c) { c.learner.policy.action_half_range(1) = 0.5; }).Validate(),
               std::invalid_argument);  // tilt mean up to 0.5 rad > max tilt 0.35
  EXPECT_THROW(PolicyCore(with([](PolicyConfig& c) { c.dt_s = -1.0; })), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::policy
