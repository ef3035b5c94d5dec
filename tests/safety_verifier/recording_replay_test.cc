// The verifier's replay driver: a synthetic lockstep run (synthetic_run.h) replays to the same per-step verdicts
// as the simulated live node; without the verifier's wait it does not; real-time runs replay with the decision
// delay; other drones' samples are ignored; bad options and configs throw.
#include "safety_verifier/recording_replay.h"

#include <chrono>
#include <stdexcept>

#include <gtest/gtest.h>

#include "safety_verifier/safety_verifier_config.h"
#include "synthetic_run.h"

namespace skyshield::safety_verifier {
namespace {

const synthetic::SyntheticRun& TheRun() {
  static const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR);
  return run;
}

TEST(SyntheticRunTest, ExercisesTheVerifiersPaths) {
  const synthetic::SyntheticRun& run = TheRun();
  EXPECT_EQ(run.safe_commands + run.replaced_commands, run.steps);
  EXPECT_GT(run.safe_commands, 5u);
  EXPECT_GT(run.replaced_commands, 5u);
  // Steps 12 (late), 20–22 (missing) and 23 (presumed dead, arrived after the bounds).
  EXPECT_EQ(run.no_proposal_commands, 5u);
  for (const char* reason : {"safe", "not_recoverable", "obstacle", "no_proposal"}) EXPECT_GT(run.reasons.count(reason), 0u) << reason;
}

TEST(RecordingReplayTest, ReplayAgreesWithTheLiveDecisionsAtEveryStep) {
  const synthetic::SyntheticRun& run = TheRun();
  const ReplayResult result = ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1"), run.recorded);
  EXPECT_EQ(result.steps, run.steps);
  EXPECT_EQ(result.compared, run.steps);
  EXPECT_EQ(result.agree, run.steps);
  EXPECT_EQ(result.disagree, 0u);
  EXPECT_FALSE(result.first_disagreement.has_value());
  EXPECT_EQ(result.missing_commands, 0u);
  EXPECT_EQ(result.late_inputs, 1u);  // proposal(12)
  EXPECT_TRUE(result.all_agree());
}

TEST(RecordingReplayTest, WithoutTheVerifiersWaitTheReplayDisagrees) {
  // A negative control: the same recording replayed with a 1 ms wait treats every proposal and bounds as
  // late, so the verdicts change.
  const synthetic::SyntheticRun& run = TheRun();
  const ReplayResult result =
      ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1", std::chrono::milliseconds(1)), run.recorded);
  EXPECT_GT(result.disagree, 0u);
  EXPECT_FALSE(result.all_agree());
}

TEST(RecordingReplayTest, RealTimeRunReplaysWithTheDecisionDelay) {
  const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR, 60, 2, true);
  EXPECT_EQ(run.safe_commands + run.replaced_commands, run.steps);
  const auto config = BuildSafetyVerifierConfig(run.scenario, "cf1", safety_verifier::SafetyVerifierConfig{}.lockstep_wait, 5,
                                                       TimingMode::kRealTime);
  const ReplayResult result = ReplaySafetyVerifier(config, run.recorded);
  EXPECT_EQ(result.compared, run.steps);
  EXPECT_EQ(result.disagree, 0u);
  // Replayed as lockstep, the lockstep wait takes in the late proposal(12) that the real-time verifier missed.
  const ReplayResult as_lockstep = ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1"), run.recorded);
  EXPECT_GT(as_lockstep.disagree, 0u);
}

TEST(RecordingReplayTest, OtherDronesSamplesAreIgnored) {
  const synthetic::SyntheticRun& run = TheRun();
  std::vector<loop::TimedSample> samples = run.recorded;
  for (const loop::TimedSample& s : run.recorded) {
    loop::TimedSample other = s;
    std::visit([](auto& sample) {
      if constexpr (std::is_same_v<std::decay_t<decltype(sample)>, loop::HealthSample>) {
        sample.report.drone_id = "cf2";
      } else {
        sample.drone_id = "cf2";
      }
    }, other.sample);
    if (auto* c = std::get_if<loop::CommandSample>(&other.sample)) c->u(0) += 0.01;  // would disagree if read
    samples.push_back(other);
  }
  const ReplayResult result = ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1"), samples);
  EXPECT_EQ(result.compared, run.steps);
  EXPECT_EQ(result.disagree, 0u);
}

TEST(ReplaySafetyVerifierTest, BadToleranceThrows) {
  const synthetic::SyntheticRun& run = TheRun();
  ReplayOptions options;
  options.tolerance = -1.0;
  EXPECT_THROW(ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1"), {}, options), std::invalid_argument);
  options.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ReplaySafetyVerifier(BuildSafetyVerifierConfig(run.scenario, "cf1"), {}, options), std::invalid_argument);
}

TEST(ReplaySafetyVerifierTest, InvalidConfigThrows) {
  const synthetic::SyntheticRun& run = TheRun();
  safety_verifier::SafetyVerifierConfig config = BuildSafetyVerifierConfig(run.scenario, "cf1");
  config.dt_s = -1.0;
  EXPECT_THROW(ReplaySafetyVerifier(config, {}), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::safety_verifier
