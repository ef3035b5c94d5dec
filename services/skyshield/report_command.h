#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

/// `skyshield report <run dir>`: regenerates summary.json, the figures and index.html from the run directory's
/// manifest, scenario copy and recordings. Exit codes: 0 written, 1 a recording or output failed, 2 not a run
/// directory / bad manifest or scenario.
int RunReportCommand(const std::string& run_dir, std::ostream& out, std::ostream& err);

/// `skyshield report <dir> --recordings FILE...`: first makes <dir> a run directory of those recordings (they
/// lie inside it; report::AdoptRecordings writes manifest.json and scenario.textproto from their headers), then
/// reports it as above. Exit 2 as above and also for recordings outside <dir>, unreadable, without a mode, of
/// different scenarios or timings, or a <dir> that is already a run directory.
int RunReportCommand(const std::string& run_dir, const std::vector<std::string>& recordings, std::ostream& out,
                     std::ostream& err);

void AddReportCommand(CLI::App& app);

}  // namespace skyshield::cli
