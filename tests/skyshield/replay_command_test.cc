// `skyshield replay`: a synthetic lockstep run (tests/safety_verifier/synthetic_run.h) written as a recording
// replays to the same per-step verdicts; a tampered command is found at its step; bad files are refused; truncated
// and corrupt files replay what they hold. The replay driver itself: tests/safety_verifier/recording_replay_test.cc.
#include "skyshield/replay_command.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds/qos_profiles.h"
#include "recording/recording_format.h"
#include "recording/recording_writer.h"
#include "dds/recording_codec.h"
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

void WriteRecording(const std::string& path, const synthetic::SyntheticRun& run, const std::vector<loop::TimedSample>& samples,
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
  for (const loop::TimedSample& s : samples) writer.Append(dds::EncodeRecordedSample(s.sample, s.receive_time_ns));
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
size_t CommandIndex(const std::vector<loop::TimedSample>& samples, uint64_t step) {
  for (size_t i = 0; i < samples.size(); ++i) {
    if (const auto* c = std::get_if<loop::CommandSample>(&samples[i].sample); c != nullptr && c->state_seq == step) return i;
  }
  throw std::logic_error("no command for step " + std::to_string(step));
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
  std::vector<loop::TimedSample> samples = run.recorded;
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
  std::vector<loop::TimedSample> samples = run.recorded;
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
  std::vector<loop::TimedSample> samples = run.recorded;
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
  // The prefix agrees, but a part of the flight was not checked: not a pass.
  EXPECT_EQ(out.exit_code, 1) << out.json.dump(2);
  EXPECT_NE(out.err.find("the recording ends truncated"), std::string::npos) << out.err;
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
  for (const loop::TimedSample& s : run.recorded) {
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
  EXPECT_EQ(out.exit_code, 1) << out.json.dump(2);
  EXPECT_NE(out.err.find("1 corrupt record"), std::string::npos) << out.err;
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

}  // namespace
}  // namespace skyshield::cli
