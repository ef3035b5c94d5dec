#pragma once

#include <CLI/CLI.hpp>

namespace skyshield::cli {

/// `skyshield verify [FILE] [--batch]`: the offline shield check (README "skyshield verify").
/// Exit codes: 0 all cases evaluated, 2 malformed input (a one-line error naming the field on stderr).
void AddVerifyCommand(CLI::App& app);

}  // namespace skyshield::cli
