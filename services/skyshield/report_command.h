#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "config/scenario.h"
#include "experiment_report.h"

namespace skyshield::cli {

/// Reads a recording for the report: every sample decoded (recording_codec.h) and validated as the services
/// validate it (loop::Check*, the drone of the first state, the scenario's input box); what fails is counted,
/// not used.
/// @throws std::runtime_error if the file cannot be read as a recording.
LoadedRecording LoadRecordingForReport(const std::string& path, const config::Scenario& scenario);

/// `skyshield report <run dir>`: regenerates summary.json, the figures and index.html from the run directory's
/// manifest, scenario copy and recordings. Exit codes: 0 written, 1 a recording or output failed, 2 not a run
/// directory / bad manifest or scenario.
int RunReportCommand(const std::string& run_dir, std::ostream& out, std::ostream& err);

void AddReportCommand(CLI::App& app);

}  // namespace skyshield::cli
