#pragma once

#include <CLI/CLI.hpp>

namespace skyshield::cli {

/// `skyshield up`: starts the five services of one drone as separate processes (README "skyshield up"),
/// supervises them until the flight ends, a service fails or SIGINT/SIGTERM, stops them cleanly and returns
/// non-zero if any failed.
void AddUpCommand(CLI::App& app);

}  // namespace skyshield::cli
