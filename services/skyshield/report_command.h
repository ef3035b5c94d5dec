#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

/// `skyshield report <run dir>`: regenerates summary.json, the figures and index.html from the run directory's
/// manifest, scenario copy and recordings. Exit codes: 0 written, 1 a recording or output failed, 2 not a run
/// directory / bad manifest or scenario.
int RunReportCommand(const std::string& run_dir, std::ostream& out, std::ostream& err);

void AddReportCommand(CLI::App& app);

}  // namespace skyshield::cli
