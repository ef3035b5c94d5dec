#include "report_command.h"

#include <iostream>

#include "config/scenario_loader.h"
#include "exit_codes.h"
#include "loop/loop_validation.h"
#include "recording/recording_reader.h"
#include "recording_codec.h"
#include "util/input_error.h"

namespace skyshield::cli {

namespace {

std::optional<std::string> Check(const LoopSample& sample, const std::string& drone, const config::Scenario& scenario) {
  return std::visit(
      [&](const auto& s) -> std::optional<std::string> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, loop::StateSample>) return loop::CheckState(s, drone);
        if constexpr (std::is_same_v<T, loop::GoalSample>) return loop::CheckGoal(s, drone);
        if constexpr (std::is_same_v<T, loop::ProposalSample>) return loop::CheckProposal(s, drone);
        if constexpr (std::is_same_v<T, loop::BoundsSample>) return loop::CheckBounds(s, drone);
        if constexpr (std::is_same_v<T, loop::CommandSample>) {
          return loop::CheckCommand(s, drone, scenario.quadrotor.InputLower(), scenario.quadrotor.InputUpper());
        }
        if constexpr (std::is_same_v<T, loop::WorldSample>) return loop::CheckWorld(s, drone);
        if constexpr (std::is_same_v<T, loop::TruthSample>) return loop::CheckTruth(s, drone);
        return std::nullopt;  // health: counters and text, not used for measures
      },
      sample);
}

}  // namespace

LoadedRecording LoadRecordingForReport(const std::string& path, const config::Scenario& scenario) {
  const recording::RecordingContents contents = recording::ReadRecording(path);
  LoadedRecording loaded;
  loaded.corrupt_records = contents.corrupt_records;
  loaded.end = contents.end == recording::RecordingEnd::kTruncated    ? "truncated"
               : contents.end == recording::RecordingEnd::kUnreadable ? "unreadable"
                                                                       : "clean";
  loaded.drone_id = contents.header.drone_id();
  loaded.mode = contents.header.mode() == recording::proto::SHIELD_MODE_RESTRICTIVE ? "restrictive"
                : contents.header.mode() == recording::proto::SHIELD_MODE_LEARNED   ? "learned"
                                                                                     : "unspecified";
  loaded.seed = contents.header.seed();
  for (const auto& recorded : contents.samples) {
    std::string error;
    auto sample = DecodeRecordedSample(recorded, &error);
    if (!sample) {
      ++loaded.undecodable;
      continue;
    }
    // The header names the run's drone; samples of any other drone on the domain are not this flight's.
    if (Check(*sample, loaded.drone_id, scenario)) {
      ++loaded.rejected;
      continue;
    }
    loaded.samples.push_back(TimedSample{std::move(*sample), recorded.receive_time_ns()});
  }
  return loaded;
}

int RunReportCommand(const std::string& run_dir, std::ostream& out, std::ostream& err) {
  try {
    const ExperimentReport report = WriteExperimentReport(run_dir, LoadRecordingForReport);
    out << "skyshield report: wrote " << report.files.size() << " files into " << run_dir << " (open "
        << run_dir << "/index.html)\n";
    return kExitOk;
  } catch (const util::InputError& e) {
    err << "skyshield report: " << run_dir << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const config::ScenarioSyntaxError& e) {
    err << "skyshield report: " << run_dir << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "skyshield report: " << run_dir << ": " << e.what() << '\n';
    return kExitFailure;
  }
}

void AddReportCommand(CLI::App& app) {
  auto run_dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("report", "Regenerate an experiment's summary.json, figures and index.html from its run directory");
  cmd->add_option("run_dir", *run_dir, "the experiment's run directory (results/<timestamp>)")->required()->check(CLI::ExistingDirectory);
  cmd->callback([run_dir]() { throw CLI::RuntimeError(RunReportCommand(*run_dir, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
