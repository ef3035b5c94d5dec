#pragma once

#include <stdexcept>
#include <string>

#include "config/proto/scenario.pb.h"
#include "config/scenario.h"
#include "sim/closed_loop_flight.h"
#include "sim/fixed_box_calibration.h"
#include "util/input_error.h"

// Reading a scenario: text format → proto (syntax, unknown fields: line and column) → validated
// Scenario (ranges, sizes, non-finite numbers, geometry: the field's path). Both errors are bad
// input (exit code 2 in the CLI).

namespace skyshield::config {

/// A text-format error: `<source>:<line>:<column>: <parser message>` (lines and columns from 1),
/// e.g. `canyon.textproto:12:5: Message type "skyshield.config.proto.World" has no field named
/// "wals".` Bad input (util::BadInput): exit code 2.
class ScenarioSyntaxError : public util::BadInput {
 public:
  ScenarioSyntaxError(const std::string& source, int line, int column, const std::string& message);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

/// Parses text format with google::protobuf::TextFormat::Parser (unknown fields are errors).
/// @param source_name the file name for messages.
/// @throws ScenarioSyntaxError on the first syntax error or unknown field.
proto::Scenario ParseScenarioText(const std::string& text, const std::string& source_name);

/// Validates every field and builds the Scenario. Each problem is reported with the field's path in
/// the text format, e.g. `field 'world.walls[2].polygon_xy': not convex (turns both ways at vertex
/// 3)`. Checks: required fields present (name, mode, world, worst_case_envelope); every number
/// finite; ranges (the libraries' preconditions, each on its own field); repeated fields of the
/// documented size; wall polygons with >= 3 vertices, strictly convex, non-degenerate, z_min <
/// z_max, unique names; cross-field consistency (hover possible inside U, initial log-std inside
/// its clamp, log_capacity >= 2N + 1, RK4 rate >= 500 Hz, landing altitude at or above the rest
/// height, the start footprint clear of every wall).
/// @param require_envelope false only to calibrate the envelope itself (`skyshield fly
///        --calibrate-envelope`): a missing worst_case_envelope then leaves
///        Scenario::has_worst_case_envelope false (a present one is still validated).
/// @throws util::InputError naming the field.
Scenario ScenarioFromProto(const proto::Scenario& scenario, bool require_envelope = true);

/// ParseScenarioText then ScenarioFromProto.
/// @throws ScenarioSyntaxError or util::InputError.
Scenario ParseScenario(const std::string& text, const std::string& source_name,
                       bool require_envelope = true);

/// Reads and parses a scenario file.
/// @throws util::InputError (field = the path) if the file cannot be read; else as ParseScenario.
Scenario LoadScenarioFile(const std::string& path, bool require_envelope = true);

/// The `worst_case_envelope { ... }` block of a scenario for a calibration result, with a comment
/// saying how to regenerate it (pasted into deploy/scenarios/*.textproto).
std::string FormatEnvelopeTextproto(const sim::EnvelopeCalibration& calibration,
                                    const std::string& scenario_path);

/// The `fixed_box { ... }` block for a calibration result, with upper = clipped_upper and lower = −clipped_upper
/// (the calibrated box clipped into the worst-case envelope; the block says when clipping changed it), the
/// calibration's figures and how to regenerate it.
/// `held_out` says how the calibration seeds relate to the envelope's and the experiment's (free text).
std::string FormatFixedBoxTextproto(const sim::FixedBoxCalibration& calibration, const dynamics::State& clipped_upper,
                                    const std::string& scenario_path, const std::string& held_out);

}  // namespace skyshield::config
