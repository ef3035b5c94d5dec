#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "config/scenario.h"

namespace skyshield::cli {

/// Adds `--mode restrictive|learned|fixed_box|learned_calibrated` (config::ShieldModeNames) to `command`; `mode` stays unset when the option is not given (callers
/// then fly the scenario's mode, so that the mode reported is always the mode flown).
CLI::Option* AddShieldModeOption(CLI::App& command, std::optional<config::ShieldMode>& mode, const std::string& help);

}  // namespace skyshield::cli
