#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

/// Options of `skyshield dlu`; unset optionals keep the JSON config's (or the default) value.
struct DluCommandOptions {
  std::string input = "-";   ///< CSV file (learning/dlu_replay.h documents the columns); '-' = stdin
  std::string config_path;   ///< optional JSON config (report::ParseDluReplayConfigJson keys)
  std::optional<int> horizon;
  std::optional<double> k_sigma;
  bool restrictive = false;
  std::vector<double> worst_case_lower;  ///< 6 values or empty
  std::vector<double> worst_case_upper;  ///< 6 values or empty
  std::optional<double> dt_s;
  std::optional<double> mass_kg;
};

/// Runs the DLU over the CSV and writes the result as JSON (report::DluReplayResultToJson) to
/// `out`. Exit codes: 0 done; 2 malformed input (unreadable file, bad CSV line, bad config), with
/// one line on `err` naming the file and the line/column or key.
int RunDluCommand(const DluCommandOptions& options, std::istream& in, std::ostream& out,
                  std::ostream& err);

/// `skyshield dlu [--input FILE] [--config FILE.json] [--horizon N] [--k K] [--restrictive]
///                [--worst-case-lower 6×V] [--worst-case-upper 6×V] [--dt S] [--mass-kg M]`:
/// offline replay of the disturbance learning unit over a recorded flight; prints per-dimension
/// coverage and mean bound width, and the same for the worst-case envelope, as JSON on stdout.
/// The callback throws CLI::RuntimeError carrying the exit code (0 or 2).
void AddDluCommand(CLI::App& app);

}  // namespace skyshield::cli
