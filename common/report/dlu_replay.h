#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "learning/disturbance_coverage.h"
#include "learning/dlu_config.h"
#include "learning/hover_linear_model.h"
#include "learning/learning_types.h"

// Offline replay of the disturbance learning unit (paper §IV-C, DESIGN §4) over a recorded flight (the `skyshield dlu`
// command; no DDS): CSV in, coverage and bound widths out (a report, as JSON).
//
// CSV format: one row per control step t, comma-separated, 9 columns in this order:
//
//     x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad
//
// the measured state x_t and the input u_t applied from t to t+1 (the command of step t). An
// optional first line with exactly these names is a header. Blank lines and lines starting with
// '#' are skipped. Every value must be a finite decimal number.

namespace skyshield::report {

/// A recorded sequence of states and applied inputs.
struct DluRecording {
  std::vector<learning::State> states;
  std::vector<learning::Input> inputs;
  /// 1-based line number of each row in the CSV.
  std::vector<int> line_numbers;
};

/// Malformed CSV: line (1-based) and column (1-based, 0 if the whole line is wrong) of the first
/// problem; what() is one line, e.g. "line 7, column 4 (vx_mps): 'abc' is not a number".
class CsvFormatError : public std::runtime_error {
 public:
  /// @param column_name appended in parentheses after the column when not empty.
  CsvFormatError(int line, int column, const std::string& column_name, const std::string& message);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

/// The column names, in order.
const std::array<const char*, 9>& DluCsvColumns();

/// @throws CsvFormatError on a malformed line (wrong number of columns, a value that is not a
///         finite number, a header that is not exactly DluCsvColumns()).
DluRecording ParseDluCsv(std::istream& in);

/// What the replay needs: the DLU's configuration and the model's parameters.
struct DluReplayConfig {
  learning::DluConfig dlu;
  double dt_s = 0.02;
  double mass_kg = 0.032;
  double gravity_mps2 = 9.81;

  /// @throws std::invalid_argument if dlu.Validate() throws or dt_s, mass_kg or gravity_mps2 is not
  ///         finite and > 0.
  void Validate() const;
};

/// Reads a JSON object into `base` (fields absent keep base's values). Keys: horizon, k_sigma,
/// restrictive, learned_dimensions, worst_case_lower, worst_case_upper (6 numbers each),
/// min_training_samples, log_capacity, center_targets, sgd {alpha, eta0, power_t, fit_intercept},
/// calibration {enabled (true: bound_rule WINDOWED_COVERAGE), target_coverage, window, min_samples, k_min,
/// k_max}, bound_rule ("PAPER_K3", "WINDOWED_COVERAGE" or "CALIBRATED"), validity_calibration {target_validity,
/// gamma, k_min, k_max}, dt_s, mass_kg, gravity_mps2.
/// @throws std::invalid_argument naming the key if a key is unknown or has the wrong type or size.
DluReplayConfig ParseDluReplayConfigJson(const nlohmann::json& j, DluReplayConfig base = {});

/// Per-dimension figures of a replay.
struct DluReplayDimension {
  /// Share of w_t inside the bounds in force (all kinds), and over LEARNED steps only.
  double coverage = 0.0;
  double learned_coverage = 0.0;
  /// Mean of upper − lower over the scored steps, and over LEARNED steps only.
  double mean_width = 0.0;
  double learned_mean_width = 0.0;
  /// Share of w_t inside the worst-case envelope and its width.
  double worst_case_coverage = 0.0;
  double worst_case_width = 0.0;
};

struct DluReplayResult {
  std::int64_t rows = 0;
  /// Steps whose disturbance was measured and scored (rows − 1).
  std::int64_t scored_steps = 0;
  std::int64_t learned_steps = 0;
  std::int64_t warmup_steps = 0;
  std::int64_t worst_case_steps = 0;
  learning::Coverage coverage;
  std::array<DluReplayDimension, learning::kStateSize> dimensions{};
  int horizon = 0;
  double k_sigma = 0.0;
  bool restrictive = false;
};

/// Runs the DLU over the recording: for row t, Observe(x_t, u_{t−1}); the bounds published after
/// row t are scored against w_t measured at row t+1.
/// @throws std::invalid_argument if config.Validate() throws or states and inputs differ in count.
DluReplayResult RunDluReplay(const DluReplayConfig& config, const DluRecording& recording);

/// {"rows", "scored_steps", "horizon", "k_sigma", "restrictive",
///  "steps_by_kind": {"LEARNED", "WARMUP", "WORST_CASE"},
///  "coverage": {"overall", "overall_learned", "overall_worst_case"},
///  "dimensions": {"x": {coverage, learned_coverage, mean_width, learned_mean_width,
///                       worst_case_coverage, worst_case_width}, ... "vz": {...}}}
/// Shares are null where no step was counted.
nlohmann::json DluReplayResultToJson(const DluReplayResult& result);

}  // namespace skyshield::report
