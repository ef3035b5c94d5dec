#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "loop/loop_messages.h"
#include "loop/loop_sample.h"
#include "safety_verifier_config.h"
#include "safety_verifier_core.h"

// The verifier's replay driver (`skyshield replay`): the safety verifier's decisions (SafetyVerifierCore, DESIGN
// §3) re-run offline on a recording, step by step, and compared with the commands the live verifier published.
// DDS-free (the samples are decoded already).

namespace skyshield::safety_verifier {


struct ReplayOptions {
  /// |recorded − replayed| allowed per command value (thrust N, roll rad, pitch rad).
  double tolerance = 1e-12;
  /// How many disagreeing steps ReplayResult::disagreeing_steps lists.
  size_t max_listed_disagreements = 100;
};

/// One step whose replayed command differs from the recorded one.
struct CommandMismatch {
  uint64_t step = 0;
  /// The fields that differ: "safe", "source", "reason", "thrust_n", "roll_rad", "pitch_rad", "verdict_step",
  /// "bounds_kind", "proposal_received"; or "decision" when the replay decided nothing for the step.
  std::vector<std::string> fields;
  loop::CommandSample recorded;
  std::optional<loop::CommandSample> replayed;
};

struct ReplayResult {
  uint64_t steps = 0;                   ///< states of the drone in the recording (distinct seq)
  uint64_t compared = 0;                ///< steps with a recorded command, compared with the replay's
  uint64_t agree = 0;
  uint64_t disagree = 0;
  uint64_t missing_commands = 0;        ///< steps whose command the recording lacks (decided, not compared)
  uint64_t commands_without_state = 0; ///< recorded commands for a step whose state the recording lacks
  uint64_t late_inputs = 0;             ///< inputs received after their step's wait (fed after its decision)
  uint64_t rejected_samples = 0;        ///< samples the verifier core rejected (as the live one would have)
  std::optional<CommandMismatch> first_disagreement;
  std::vector<uint64_t> disagreeing_steps;  ///< the first ReplayOptions::max_listed_disagreements
  bool all_agree() const { return compared > 0 && disagree == 0; }
};

/// Replays the safety verifier over the samples of `config.drone_id` in `samples` (file order, receive times
/// from the recorder) and compares each decided command(k) with the recorded command(k).
///
/// Step order, for each recorded state(k) by increasing k, with the verifier's wait w = config.lockstep_wait
/// (lockstep) or config.realtime_decision_delay (real time):
/// 1. the inputs received before state(k) whose step has come (goal.seq, state_seq ≤ k; the world always)
///    and that were not fed yet, in receive order;
/// 2. OnState(k); then the inputs of steps ≤ k received within w after state(k) (receive time ≤ that of
///    state(k) + w), in receive order, polling after each as the node does;
/// 3. if that decided nothing, Poll far past the deadline: the verifier decides without the missing inputs.
/// Inputs received later than w are fed after the decision (they count as late_inputs if their step was
/// replayed): the live verifier had decided without them too. Health, truth and other drones' samples are
/// ignored. The recorder's receive times stand in for the verifier's: lockstep runs replay exactly unless an
/// input arrived within a few ms of the end of w; real-time runs (w of a few ms) replay approximately.
///
/// Compared per step: safe, source, reason, the three command values (to options.tolerance), verdict_step,
/// bounds_kind, proposal_received.
/// @throws std::invalid_argument if the config is invalid or options.tolerance is negative or not finite.
ReplayResult ReplaySafetyVerifier(const SafetyVerifierConfig& config, const std::vector<loop::TimedSample>& samples,
                                  const ReplayOptions& options = {});

/// The fields of a command as JSON: state_seq, safe, source, reason, thrust_n, roll_rad, pitch_rad,
/// verdict_step, bounds_kind, proposal_received.
nlohmann::json CommandToJson(const loop::CommandSample& command);
/// {steps, compared, agree, disagree, missing_commands, commands_without_state, late_inputs,
///  rejected_samples, first_disagreement: null | {step, fields, recorded, replayed}, disagreeing_steps}.
nlohmann::json ReplayResultToJson(const ReplayResult& result);

}  // namespace skyshield::safety_verifier
