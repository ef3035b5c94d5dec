#include "report_command.h"

#include <iostream>

#include "config/scenario_loader.h"
#include "exit_codes.h"
#include "dds/recording_codec.h"
#include "report/experiment_report.h"
#include "report/recordings_manifest.h"
#include "util/input_error.h"

namespace skyshield::cli {

int RunReportCommand(const std::string& run_dir, std::ostream& out, std::ostream& err) {
  try {
    const report::ExperimentReport report = report::WriteExperimentReport(run_dir, dds::LoadValidatedRecording);
    out << "skyshield report: wrote " << report.files.size() << " files into " << run_dir << " (open "
        << run_dir << "/index.html)\n";
    if (report.price_of_honesty_flights > 0) {
      out << "skyshield report: price of honesty: " << report.price_of_honesty_flights << " learned flight(s) re-decided under "
          << report.summary.at("price_of_honesty").size() << " bound rules in " << report.price_of_honesty_seconds << " s\n";
    }
    // The report is written either way; its data are incomplete when a recording is damaged or unusable.
    const std::vector<std::string> incomplete = report::IncompleteFlights(report);
    for (const std::string& problem : incomplete) err << "skyshield report: " << problem << '\n';
    return incomplete.empty() ? kExitOk : kExitFailure;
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

int RunReportCommand(const std::string& run_dir, const std::vector<std::string>& recordings, std::ostream& out,
                     std::ostream& err) {
  if (recordings.empty()) return RunReportCommand(run_dir, out, err);
  try {
    const report::ExperimentManifest manifest = report::AdoptRecordings(run_dir, recordings);
    out << "skyshield report: " << run_dir << " is now a run directory of " << manifest.flights.size()
        << " recording(s) of " << manifest.scenario_name << " (manifest.json, scenario.textproto)\n";
  } catch (const util::InputError& e) {
    err << "skyshield report: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "skyshield report: " << run_dir << ": " << e.what() << '\n';
    return kExitFailure;
  }
  return RunReportCommand(run_dir, out, err);
}

void AddReportCommand(CLI::App& app) {
  auto run_dir = std::make_shared<std::string>();
  auto recordings = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("report", "Regenerate an experiment's summary.json, figures and index.html from its run directory");
  cmd->add_option("run_dir", *run_dir, "the experiment's run directory (results/<timestamp>)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--recordings", *recordings,
                  "make run_dir a run directory of these recordings first (skyshield record, fly --record, "
                  "docker-compose's recorder; files inside run_dir)")
      ->check(CLI::ExistingFile);
  cmd->callback([run_dir, recordings]() { throw CLI::RuntimeError(RunReportCommand(*run_dir, *recordings, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
