#include "replay_command.h"

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "config/scenario_loader.h"
#include "exit_codes.h"
#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "dds/recording_codec.h"
#include "safety_verifier/recording_replay.h"
#include "util/input_error.h"

namespace skyshield::cli {

int RunReplayCommand(const ReplayCommandOptions& options, std::ostream& out, std::ostream& err) {
  recording::RecordingContents contents;
  try {
    contents = recording::ReadRecording(options.path);
  } catch (const recording::RecordingError& e) {
    err << "skyshield replay: " << e.what() << '\n';
    return kExitBadInput;
  }
  const recording::proto::RecordingHeader& header = contents.header;
  if (header.scenario_text().empty()) {
    err << "skyshield replay: " << options.path << ": the recording holds no scenario text\n";
    return kExitBadInput;
  }
  const std::string drone_id = options.drone_id ? *options.drone_id : header.drone_id();
  const bool real_time = options.real_time || header.timing() == recording::proto::TIMING_MODE_REAL_TIME;
  safety_verifier::SafetyVerifierConfig config;
  try {
    const std::string source = options.path + " (scenario " + (header.scenario_path().empty() ? header.scenario_name() : header.scenario_path()) + ")";
    const config::Scenario scenario = config::ParseScenario(header.scenario_text(), source);
    config = safety_verifier::BuildSafetyVerifierConfig(scenario, drone_id, std::chrono::milliseconds(options.input_wait_ms),
                                              static_cast<uint64_t>(options.bounds_staleness_steps),
                                              real_time ? safety_verifier::TimingMode::kRealTime
                                                                : safety_verifier::TimingMode::kLockstep);
    config.Validate();
  } catch (const config::ScenarioSyntaxError& e) {
    err << "skyshield replay: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const util::InputError& e) {
    err << "skyshield replay: " << options.path << ": recorded scenario: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    err << "skyshield replay: " << options.path << ": " << e.what() << '\n';
    return kExitBadInput;
  }

  std::vector<loop::TimedSample> samples;
  samples.reserve(contents.samples.size());
  uint64_t undecodable = 0;
  std::string first_error;
  for (const auto& recorded : contents.samples) {
    std::string error;
    if (auto sample = dds::DecodeRecordedSample(recorded, &error)) {
      samples.push_back(loop::TimedSample{std::move(*sample), recorded.receive_time_ns()});
    } else {
      if (undecodable++ == 0) first_error = error;
    }
  }

  safety_verifier::ReplayOptions replay_options;
  replay_options.tolerance = options.tolerance;
  safety_verifier::ReplayResult result;
  try {
    result = safety_verifier::ReplaySafetyVerifier(config, samples, replay_options);
  } catch (const std::invalid_argument& e) {
    err << "skyshield replay: " << e.what() << '\n';
    return kExitBadInput;
  }
  nlohmann::json j = safety_verifier::ReplayResultToJson(result);
  j["recording"] = nlohmann::json{{"path", options.path},
                                  {"scenario", header.scenario_name()},
                                  {"drone_id", drone_id},
                                  {"mode", recording::ShieldModeName(header.mode())},
                                  {"timing", real_time ? "real_time" : "lockstep"},
                                  {"seed", header.seed()},
                                  {"software_version", header.software_version()},
                                  {"fastdds_version", header.fastdds_version()},
                                  {"samples", contents.samples.size()},
                                  {"corrupt_records", contents.corrupt_records},
                                  {"undecodable_samples", undecodable},
                                  {"end", recording::ToString(contents.end)},
                                  {"end_detail", contents.end_detail}};
  if (undecodable > 0) j["recording"]["first_decode_error"] = first_error;
  out << j.dump(2) << '\n';
  // Agreement on what could be read is not agreement on the flight: a damaged recording fails the replay.
  std::string damage;
  if (contents.end != recording::RecordingEnd::kClean) damage = std::string("the recording ends ") + recording::ToString(contents.end);
  if (contents.corrupt_records > 0) {
    damage += (damage.empty() ? "" : ", ") + std::to_string(contents.corrupt_records) + " corrupt record" +
              (contents.corrupt_records == 1 ? "" : "s") + " skipped";
  }
  if (undecodable > 0) damage += (damage.empty() ? "" : ", ") + std::to_string(undecodable) + " undecodable samples";
  if (!damage.empty()) {
    err << "skyshield replay: " << options.path << ": " << damage << "; only what could be read was replayed\n";
    return kExitFailure;
  }
  return result.all_agree() ? kExitOk : kExitFailure;
}

void AddReplayCommand(CLI::App& app) {
  auto options = std::make_shared<ReplayCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Re-run the safety verifier on a recording and compare every decided command with the recorded one (JSON)");
  cmd->add_option("file", options->path, "recording file (skyshield record)")->required();
  cmd->add_option("--drone-id", options->drone_id, "drone to replay (default: the recording's)");
  cmd->add_option("--input-wait-ms", options->input_wait_ms, "the live verifier's --input-wait-ms")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  cmd->add_option("--bounds-staleness-steps", options->bounds_staleness_steps, "the live verifier's --bounds-staleness-steps")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_flag("--real-time", options->real_time, "replay as a --real-time run (default: as the header says)");
  cmd->add_option("--tolerance", options->tolerance, "allowed difference per command value")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([options]() { throw CLI::RuntimeError(RunReplayCommand(*options, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
