#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dynamics/attitude_lag_identification.h"
#include "loop/loop_messages.h"

namespace skyshield::cli {

/// Options of `skyshield identify`: exactly one of recording_path and trace_path.
struct IdentifyCommandOptions {
  std::string recording_path;
  std::string trace_path;
  /// Trace only: fit the true attitude (true_roll_rad, true_pitch_rad) instead of the estimate's.
  bool truth = false;
  bool json = false;
};

/// The airborne transitions of a flight, per tilt axis, and the control period they are sampled at.
struct AttitudeLagData {
  std::vector<dynamics::AttitudeTransition> roll;
  std::vector<dynamics::AttitudeTransition> pitch;
  double period_s = 0.0;
  /// Steps (trace rows, states) read, and of them the ones that gave no transition (on the ground, at a gap in
  /// the steps, or with no applied input yet).
  std::int64_t steps = 0;
  std::int64_t skipped_steps = 0;
};

/// The transitions of a `skyshield fly --trace` CSV: row k gives θ_k (meas_roll_rad, meas_pitch_rad, or the
/// true_* columns with `truth`) and the input applied from k to k+1 (roll_rad, pitch_rad), row k+1 gives
/// θ_{k+1}; only rows whose step had no ground contact (ground_contact = 0) and whose next row is step k+1.
/// T is the rows' time step, which must be the same throughout (to 1e-6 s).
/// @throws util::InputError naming `source` if a column is missing, a cell is no number, or the time step varies.
AttitudeLagData AttitudeLagDataFromTrace(std::istream& in, const std::string& source, bool truth);

/// The transitions of a flight's `state` samples (any order; sorted by seq here): the state of seq k−1 gives
/// θ_{k−1}, the state of seq k the input applied from k−1 to k and θ_k. Airborne steps only: from the first state
/// whose z is 1 cm above the first state's z to the last such state.
AttitudeLagData AttitudeLagDataFromStates(std::vector<loop::StateSample> states, double period_s);

/// `skyshield identify --trace FILE | --recording FILE [--truth] [--json]`: prints τ per axis and pooled with its
/// 95 % interval, a, the free fit's a and b, the residual RMS and the samples (dynamics::IdentifyAttitudeLag).
/// Exit codes: 0 identified; 1 the data show no lag of that form (a ∉ (0, 1)); 2 bad input (a file that cannot be
/// read, a bad trace, too few airborne samples), one line on `err` naming the file.
int RunIdentifyCommand(const IdentifyCommandOptions& options, std::ostream& out, std::ostream& err);

void AddIdentifyCommand(CLI::App& app);

}  // namespace skyshield::cli
