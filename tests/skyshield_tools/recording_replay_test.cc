// `skyshield replay`: a synthetic lockstep run (synthetic_run.h) written as a recording replays to the same
// per-step verdicts; a tampered command is found at its step; bad files are refused; truncated and corrupt
// files replay what they hold.
#include "recording_replay.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "dds/qos_profiles.h"
#include "recording/recording_format.h"
#include "recording/recording_writer.h"
#include "recording_codec.h"
#include "replay_command.h"
#include "synthetic_run.h"

namespace skyshield::cli {
namespace {

std::string TempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "skyshield_replay_" + info->test_suite_name() + "_" + info->name() + "_" + suffix;
}

const synthetic::SyntheticRun& TheRun() {
  static const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR);
  return run;
}

void WriteRecording(const std::string& path, const synthetic::SyntheticRun& run, const std::vector<TimedSample>& samples,
                    recording::proto::TimingMode timing = recording::proto::TIMING_MODE_LOCKSTEP) {
  recording::proto::RecordingHeader header;
  header.set_scenario_name(run.scenario.name);
  header.set_scenario_path("deploy/scenarios/canyon.textproto");
  header.set_scenario_text(run.scenario_text);
  header.set_mode(recording::proto::SHIELD_MODE_LEARNED);
  header.set_seed(1);
  header.set_drone_id("cf1");
  header.set_timing(timing);
  recording::RecordingWriter writer(path, header);
  for (const TimedSample& s : samples) writer.Append(EncodeRecordedSample(s.sample, s.receive_time_ns));
  writer.Close();
}

struct ReplayOutput {
  int exit_code = -1;
  nlohmann::json json;
  std::string err;
};

ReplayOutput Replay(const std::string& path, ReplayCommandOptions options = {}) {
  options.path = path;
  std::ostringstream out, err;
  ReplayOutput result;
  result.exit_code = RunReplayCommand(options, out, err);
  result.err = err.str();
  if (!out.str().empty()) result.json = nlohmann::json::parse(out.str());
  return result;
}

// The index in run.recorded of command(step).
size_t CommandIndex(const std::vector<TimedSample>& samples, uint64_t step) {
  for (size_t i = 0; i < samples.size(); ++i) {
    if (const auto* c = std::get_if<loop::CommandSample>(&samples[i].sample); c != nullptr && c->state_seq == step) return i;
  }
  throw std::logic_error("no command for step " + std::to_string(step));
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
  const ReplayResult result = ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1"), run.recorded);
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
      ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1", std::chrono::milliseconds(1)), run.recorded);
  EXPECT_GT(result.disagree, 0u);
  EXPECT_FALSE(result.all_agree());
}

TEST(RecordingReplayTest, RealTimeRunReplaysWithTheDecisionDelay) {
  const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR, 60, 2, true);
  EXPECT_EQ(run.safe_commands + run.replaced_commands, run.steps);
  const auto config = safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1", safety_verifier::SafetyVerifierConfig{}.lockstep_wait, 5,
                                                       safety_verifier::TimingMode::kRealTime);
  const ReplayResult result = ReplaySafetyVerifier(config, run.recorded);
  EXPECT_EQ(result.compared, run.steps);
  EXPECT_EQ(result.disagree, 0u);
  // Replayed as lockstep, the lockstep wait takes in the late proposal(12) that the real-time verifier missed.
  const ReplayResult as_lockstep = ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1"), run.recorded);
  EXPECT_GT(as_lockstep.disagree, 0u);
}

TEST(RecordingReplayTest, OtherDronesSamplesAreIgnored) {
  const synthetic::SyntheticRun& run = TheRun();
  std::vector<TimedSample> samples = run.recorded;
  for (const TimedSample& s : run.recorded) {
    TimedSample other = s;
    std::visit([](auto& sample) {
      if constexpr (std::is_same_v<std::decay_t<decltype(sample)>, HealthSample>) {
        sample.report.drone_id = "cf2";
      } else {
        sample.drone_id = "cf2";
      }
    }, other.sample);
    if (auto* c = std::get_if<loop::CommandSample>(&other.sample)) c->u(0) += 0.01;  // would disagree if read
    samples.push_back(other);
  }
  const ReplayResult result = ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1"), samples);
  EXPECT_EQ(result.compared, run.steps);
  EXPECT_EQ(result.disagree, 0u);
}

TEST(ReplayCommandTest, RecordingFileReplaysToTheSameVerdicts) {
  const synthetic::SyntheticRun& run = TheRun();
  const std::string path = TempPath("rec");
  WriteRecording(path, run, run.recorded);
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 0) << out.err << out.json.dump(2);
  EXPECT_EQ(out.json["steps"], run.steps);
  EXPECT_EQ(out.json["compared"], run.steps);
  EXPECT_EQ(out.json["agree"], run.steps);
  EXPECT_EQ(out.json["disagree"], 0);
  EXPECT_TRUE(out.json["first_disagreement"].is_null());
  EXPECT_EQ(out.json["recording"]["scenario"], "canyon");
  EXPECT_EQ(out.json["recording"]["drone_id"], "cf1");
  EXPECT_EQ(out.json["recording"]["mode"], "learned");
  EXPECT_EQ(out.json["recording"]["timing"], "lockstep");
  EXPECT_EQ(out.json["recording"]["end"], "clean");
  EXPECT_EQ(out.json["recording"]["corrupt_records"], 0);
  EXPECT_EQ(out.json["recording"]["undecodable_samples"], 0);
  EXPECT_EQ(out.json["recording"]["samples"], run.recorded.size());
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, RealTimeRecordingReplaysAsRealTime) {
  const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR, 60, 2, true);
  const std::string path = TempPath("rec");
  WriteRecording(path, run, run.recorded, recording::proto::TIMING_MODE_REAL_TIME);
  ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 0) << out.json.dump(2);
  EXPECT_EQ(out.json["recording"]["timing"], "real_time");
  // The same samples under a lockstep header replay as lockstep, and disagree; --real-time overrides it.
  WriteRecording(path, run, run.recorded, recording::proto::TIMING_MODE_UNSPECIFIED);
  out = Replay(path);
  EXPECT_EQ(out.json["recording"]["timing"], "lockstep");
  EXPECT_EQ(out.exit_code, 1);
  ReplayCommandOptions real_time;
  real_time.real_time = true;
  EXPECT_EQ(Replay(path, real_time).exit_code, 0);
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, TamperedCommandDisagreesAtItsStep) {
  const synthetic::SyntheticRun& run = TheRun();
  std::vector<TimedSample> samples = run.recorded;
  auto& seventh = std::get<loop::CommandSample>(samples[CommandIndex(samples, 7)].sample);
  const loop::CommandSample original = seventh;
  seventh.u(0) += 1e-9;
  auto& fifteenth = std::get<loop::CommandSample>(samples[CommandIndex(samples, 15)].sample);
  fifteenth.reason = fifteenth.reason == "safe" ? "obstacle" : "safe";
  const std::string path = TempPath("rec");
  WriteRecording(path, run, samples);
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_EQ(out.json["compared"], run.steps);
  EXPECT_EQ(out.json["disagree"], 2);
  EXPECT_EQ(out.json["agree"], run.steps - 2);
  const auto& first = out.json["first_disagreement"];
  ASSERT_FALSE(first.is_null());
  EXPECT_EQ(first["step"], 7);
  EXPECT_EQ(first["fields"], nlohmann::json::array({"thrust_n"}));
  EXPECT_EQ(first["recorded"]["thrust_n"].get<double>(), original.u(0) + 1e-9);
  EXPECT_EQ(first["replayed"]["thrust_n"].get<double>(), original.u(0));
  EXPECT_EQ(out.json["disagreeing_steps"], nlohmann::json::array({7, 15}));
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, DifferencesWithinTheToleranceAgree) {
  const synthetic::SyntheticRun& run = TheRun();
  std::vector<TimedSample> samples = run.recorded;
  std::get<loop::CommandSample>(samples[CommandIndex(samples, 7)].sample).u(2) += 5e-13;
  const std::string path = TempPath("rec");
  WriteRecording(path, run, samples);
  EXPECT_EQ(Replay(path).exit_code, 0);
  ReplayCommandOptions strict;
  strict.tolerance = 1e-13;
  EXPECT_EQ(Replay(path, strict).exit_code, 1);
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, MissingCommandIsNotComparedButTheStepIsDecided) {
  const synthetic::SyntheticRun& run = TheRun();
  std::vector<TimedSample> samples = run.recorded;
  samples.erase(samples.begin() + static_cast<std::ptrdiff_t>(CommandIndex(samples, 40)));
  const std::string path = TempPath("rec");
  WriteRecording(path, run, samples);
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 0) << out.json.dump(2);
  EXPECT_EQ(out.json["compared"], run.steps - 1);
  EXPECT_EQ(out.json["missing_commands"], 1);
  EXPECT_EQ(out.json["disagree"], 0);
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, TruncatedRecordingReplaysItsPrefix) {
  const synthetic::SyntheticRun& run = TheRun();
  const std::string path = TempPath("rec");
  WriteRecording(path, run, run.recorded);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  {
    std::ofstream cut(path, std::ios::binary | std::ios::trunc);
    cut.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2 + 7));
  }
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.json["recording"]["end"], "truncated");
  EXPECT_LT(out.json["steps"].get<uint64_t>(), run.steps);
  EXPECT_GT(out.json["compared"].get<uint64_t>(), 10u);
  EXPECT_EQ(out.json["disagree"], 0);
  EXPECT_EQ(out.exit_code, 0) << out.json.dump(2);
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, CorruptRecordIsCountedAndSkipped) {
  const synthetic::SyntheticRun& run = TheRun();
  const std::string path = TempPath("rec");
  WriteRecording(path, run, run.recorded);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // Damage one byte of the last command's reason.
  std::string reason;
  for (const TimedSample& s : run.recorded) {
    if (const auto* c = std::get_if<loop::CommandSample>(&s.sample)) reason = c->reason;
  }
  const size_t at = bytes.rfind(reason);
  ASSERT_NE(at, std::string::npos);
  bytes[at] = 'N';
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.json["recording"]["corrupt_records"], 1);
  EXPECT_EQ(out.json["compared"], run.steps - 1);
  EXPECT_EQ(out.json["missing_commands"], 1);
  EXPECT_EQ(out.exit_code, 0) << out.json.dump(2);
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, BadFilesExitWithTwo) {
  EXPECT_EQ(Replay("/nonexistent-directory/none.rec").exit_code, 2);
  const std::string path = TempPath("rec");
  {
    std::ofstream out(path);
    out << "this is not a recording\n";
  }
  ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.err.find("not a Skyshield recording"), std::string::npos) << out.err;
  EXPECT_TRUE(out.json.is_null());
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, RecordingWithABadScenarioExitsWithTwo) {
  const synthetic::SyntheticRun& run = TheRun();
  synthetic::SyntheticRun broken = run;
  broken.scenario_text = "name: \"canyon\"\nno_such_field: 1\n";
  const std::string path = TempPath("rec");
  WriteRecording(path, broken, run.recorded);
  ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.err.find("no_such_field"), std::string::npos) << out.err;
  broken.scenario_text.clear();
  WriteRecording(path, broken, run.recorded);
  out = Replay(path);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.err.find("no scenario text"), std::string::npos) << out.err;
  std::remove(path.c_str());
}

TEST(ReplayCommandTest, NothingToCompareIsNotAgreement) {
  const synthetic::SyntheticRun& run = TheRun();
  const std::string path = TempPath("rec");
  WriteRecording(path, run, {});
  const ReplayOutput out = Replay(path);
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_EQ(out.json["compared"], 0);
  std::remove(path.c_str());
}

TEST(ReplaySafetyVerifierTest, BadToleranceThrows) {
  const synthetic::SyntheticRun& run = TheRun();
  ReplayOptions options;
  options.tolerance = -1.0;
  EXPECT_THROW(ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1"), {}, options), std::invalid_argument);
  options.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ReplaySafetyVerifier(safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1"), {}, options), std::invalid_argument);
}

TEST(ReplaySafetyVerifierTest, InvalidConfigThrows) {
  const synthetic::SyntheticRun& run = TheRun();
  safety_verifier::SafetyVerifierConfig config = safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1");
  config.dt_s = -1.0;
  EXPECT_THROW(ReplaySafetyVerifier(config, {}), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::cli
