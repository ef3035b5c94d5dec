#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

struct ReplayCommandOptions {
  std::string path;
  std::optional<std::string> drone_id;  ///< default: the recording header's
  int input_wait_ms = 1000;             ///< the live verifier's --input-wait-ms
  int bounds_staleness_steps = 5;       ///< the live verifier's --bounds-staleness-steps
  bool real_time = false;               ///< replay as real time whatever the header says (the verifier decided 5 ms after each state)
  double tolerance = 1e-12;             ///< per command value
};

/// Replays the safety verifier over a recording (safety_verifier/recording_replay.h: the verifier built from the
/// scenario text in the header; real time if the header's timing says so or real_time is set, else lockstep) and
/// prints JSON on `out`:
/// {recording: {path, scenario, drone_id, mode, timing, seed, software_version, fastdds_version, samples,
///  corrupt_records, undecodable_samples, end, end_detail}, steps, compared, agree, disagree,
///  first_disagreement, …}. A truncated tail is replayed up to the cut and reported, not refused.
/// Exit codes: 0 every compared command agrees (and at least one was compared); 1 a disagreement or
/// nothing to compare; 2 a bad file (unreadable, not a recording, other version, bad scenario text), one
/// line on `err`.
int RunReplayCommand(const ReplayCommandOptions& options, std::ostream& out, std::ostream& err);

/// `skyshield replay FILE [--drone-id ID] [--input-wait-ms MS] [--bounds-staleness-steps N] [--real-time]
///  [--tolerance T]`. The callback throws CLI::RuntimeError carrying RunReplayCommand's exit code.
void AddReplayCommand(CLI::App& app);

}  // namespace skyshield::cli
