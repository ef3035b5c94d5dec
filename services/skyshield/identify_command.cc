#include "identify_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "config/scenario_loader.h"
#include "dds/recording_codec.h"
#include "exit_codes.h"
#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "report/number_format.h"
#include "util/csv_text.h"
#include "util/input_error.h"

namespace skyshield::cli {

namespace {

using dynamics::AttitudeTransition;

// A state 1 cm above the first state's height is airborne (README "Identifying the attitude lag").
constexpr double kAirborneRiseM = 0.01;
// The trace's time step may vary by this much (the CSV's 9 significant digits).
constexpr double kPeriodToleranceS = 1e-6;

struct TraceRow {
  double step = 0.0;
  double time_s = 0.0;
  double command_rad[2] = {0.0, 0.0};   // roll_rad, pitch_rad: applied from this step to the next
  double attitude_rad[2] = {0.0, 0.0};  // roll and pitch at this step
  bool ground_contact = false;
};

nlohmann::json FitJson(const dynamics::AttitudeLagFit& f) {
  nlohmann::json j{{"tau_s", report::NumberOrNull(f.tau_s)},
                   {"tau_low_s", report::NumberOrNull(f.tau_low_s)},
                   {"tau_high_s", report::NumberOrNull(f.tau_high_s)},
                   {"tau_std_error_s", report::NumberOrNull(f.tau_std_error_s)},
                   {"a", f.a},
                   {"a_std_error", f.a_std_error},
                   {"a_low", f.a_low},
                   {"a_high", f.a_high},
                   {"residual_rms_rad", f.residual_rms_rad},
                   {"samples", f.samples},
                   {"rejected_nonfinite", f.rejected_nonfinite},
                   {"free_fit", nullptr}};
  if (f.free_fit) {
    j["free_fit"] = {{"a", f.free_fit->a},
                     {"b", f.free_fit->b},
                     {"a_std_error", f.free_fit->a_std_error},
                     {"b_std_error", f.free_fit->b_std_error},
                     {"residual_rms_rad", f.free_fit->residual_rms_rad}};
  }
  return j;
}

std::string Fixed(double v, int decimals) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void PrintFitRow(std::ostream& out, const char* axis, const dynamics::AttitudeLagFit& f) {
  char line[256];
  const std::string free_a = f.free_fit ? Fixed(f.free_fit->a, 5) : "-";
  const std::string free_b = f.free_fit ? Fixed(f.free_fit->b, 5) : "-";
  std::snprintf(line, sizeof line, "%-7s %8s [%s, %s] %8s %8s %8s %8s %12.3e %8lld\n", axis,
                Fixed(f.tau_s * 1e3, 2).c_str(), Fixed(f.tau_low_s * 1e3, 2).c_str(), Fixed(f.tau_high_s * 1e3, 2).c_str(),
                Fixed(f.a, 5).c_str(), free_a.c_str(), free_b.c_str(), Fixed(1.0 - f.a, 5).c_str(), f.residual_rms_rad,
                static_cast<long long>(f.samples));
  out << line;
}

AttitudeLagData LoadRecordingData(const std::string& path) {
  std::string scenario_text, scenario_source;
  try {
    const recording::RecordingReader reader(path);
    scenario_text = reader.header().scenario_text();
    scenario_source = path + " (scenario " +
                      (reader.header().scenario_path().empty() ? reader.header().scenario_name()
                                                               : reader.header().scenario_path()) +
                      ")";
  } catch (const recording::RecordingError& e) {
    throw util::InputError::ForFile(path, e.what());
  }
  if (scenario_text.empty()) throw util::InputError::ForFile(path, "the recording holds no scenario text");
  const config::Scenario scenario = config::ParseScenario(scenario_text, scenario_source);
  metrics::LoadedRecording loaded;
  try {
    loaded = dds::LoadValidatedRecording(path, scenario);
  } catch (const std::runtime_error& e) {
    throw util::InputError::ForFile(path, e.what());
  }
  std::vector<loop::StateSample> states;
  for (const loop::TimedSample& timed : loaded.samples) {
    if (const auto* state = std::get_if<loop::StateSample>(&timed.sample)) states.push_back(*state);
  }
  return AttitudeLagDataFromStates(std::move(states), scenario.control_period_s);
}

AttitudeLagData LoadTraceData(const std::string& path, bool truth) {
  std::ifstream in(path);
  if (!in) throw util::InputError::ForFile(path, "cannot open the trace");
  return AttitudeLagDataFromTrace(in, path, truth);
}

}  // namespace

AttitudeLagData AttitudeLagDataFromTrace(std::istream& in, const std::string& source, bool truth) {
  std::string line;
  if (!std::getline(in, line)) throw util::InputError::ForFile(source, "empty trace (no header line)");
  const std::vector<std::string> names = util::SplitCsvLine(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      throw util::InputError::ForFile(source, "the trace has no column '" + name +
                                                  "' (a trace of `skyshield fly --trace` of this version has it)");
    }
    return static_cast<size_t>(it - names.begin());
  };
  const std::string prefix = truth ? "true_" : "meas_";
  const size_t c_step = column("step"), c_time = column("time_s"), c_ground = column("ground_contact");
  const size_t c_command[2] = {column("roll_rad"), column("pitch_rad")};
  const size_t c_attitude[2] = {column(prefix + "roll_rad"), column(prefix + "pitch_rad")};

  std::vector<TraceRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (util::TrimBlanks(line).empty()) continue;
    const std::vector<std::string> cells = util::SplitCsvLine(line);
    const auto number = [&](size_t c) {
      double v = 0.0;
      if (c >= cells.size() || !util::ParseCsvNumber(cells[c], &v)) {
        throw util::InputError::ForFile(source, "line " + std::to_string(line_no) + ": column '" + names[c] +
                                                    "' is not a number");
      }
      return v;
    };
    TraceRow row;
    row.step = number(c_step);
    row.time_s = number(c_time);
    for (int axis = 0; axis < 2; ++axis) {
      row.command_rad[axis] = number(c_command[axis]);
      row.attitude_rad[axis] = number(c_attitude[axis]);
    }
    row.ground_contact = number(c_ground) != 0.0;
    rows.push_back(row);
  }

  AttitudeLagData data;
  data.steps = static_cast<std::int64_t>(rows.size());
  for (size_t k = 0; k + 1 < rows.size(); ++k) {
    const TraceRow& now = rows[k];
    const TraceRow& next = rows[k + 1];
    if (now.ground_contact || next.step != now.step + 1.0) {
      ++data.skipped_steps;
      continue;
    }
    const double dt_s = next.time_s - now.time_s;
    if (data.period_s == 0.0) data.period_s = dt_s;
    if (!(std::abs(dt_s - data.period_s) <= kPeriodToleranceS)) {
      throw util::InputError::ForFile(source, "the time step varies (" + std::to_string(data.period_s) + " s, then " +
                                                  std::to_string(dt_s) + " s at step " +
                                                  std::to_string(static_cast<long long>(now.step)) + ")");
    }
    data.roll.push_back({now.attitude_rad[0], now.command_rad[0], next.attitude_rad[0]});
    data.pitch.push_back({now.attitude_rad[1], now.command_rad[1], next.attitude_rad[1]});
  }
  if (!rows.empty()) ++data.skipped_steps;  // the last row has no successor
  return data;
}

AttitudeLagData AttitudeLagDataFromStates(std::vector<loop::StateSample> states, double period_s) {
  std::sort(states.begin(), states.end(),
            [](const loop::StateSample& a, const loop::StateSample& b) { return a.seq < b.seq; });
  AttitudeLagData data;
  data.period_s = period_s;
  data.steps = static_cast<std::int64_t>(states.size());
  if (states.empty()) return data;
  const double ground_z_m = states.front().x(2);
  const auto airborne = [&](const loop::StateSample& s) { return s.x(2) > ground_z_m + kAirborneRiseM; };
  const auto first = std::find_if(states.begin(), states.end(), airborne);
  const auto last = std::find_if(states.rbegin(), states.rend(), airborne);
  if (first == states.end()) {
    data.skipped_steps = data.steps;
    return data;
  }
  const size_t begin = static_cast<size_t>(first - states.begin());
  const size_t end = states.size() - static_cast<size_t>(last - states.rbegin());  // one past the last airborne
  data.skipped_steps = data.steps - static_cast<std::int64_t>(end - begin) + 1;
  for (size_t k = begin + 1; k < end; ++k) {
    const loop::StateSample& before = states[k - 1];
    const loop::StateSample& after = states[k];
    if (after.seq != before.seq + 1 || after.applied_source == loop::CommandSource::kNone) {
      ++data.skipped_steps;
      continue;
    }
    // after.applied is the input held from before.seq to after.seq: [thrust, roll_c, pitch_c].
    data.roll.push_back({before.attitude_rad(0), after.applied(dynamics::kRollIndex), after.attitude_rad(0)});
    data.pitch.push_back({before.attitude_rad(1), after.applied(dynamics::kPitchIndex), after.attitude_rad(1)});
  }
  return data;
}

int RunIdentifyCommand(const IdentifyCommandOptions& options, std::ostream& out, std::ostream& err) {
  const bool from_trace = !options.trace_path.empty();
  const std::string& path = from_trace ? options.trace_path : options.recording_path;
  if (from_trace == !options.recording_path.empty()) {
    err << "skyshield identify: give exactly one of --trace FILE and --recording FILE\n";
    return kExitBadInput;
  }
  if (options.truth && !from_trace) {
    err << "skyshield identify: " << path << ": --truth needs a trace (a recording holds no true attitude)\n";
    return kExitBadInput;
  }
  AttitudeLagData data;
  try {
    data = from_trace ? LoadTraceData(path, options.truth) : LoadRecordingData(path);
  } catch (const util::InputError& e) {
    err << "skyshield identify: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const config::ScenarioSyntaxError& e) {
    err << "skyshield identify: " << path << ": recorded scenario: " << e.what() << '\n';
    return kExitBadInput;
  }
  const auto too_few = std::min(data.roll.size(), data.pitch.size()) <
                       static_cast<size_t>(dynamics::kMinAttitudeLagSamples);
  if (too_few || !(data.period_s > 0.0)) {
    err << "skyshield identify: " << path << ": " << data.roll.size() << " airborne transitions of " << data.steps
        << " steps, needs at least " << dynamics::kMinAttitudeLagSamples << '\n';
    return kExitBadInput;
  }
  dynamics::AttitudeLagIdentification id;
  try {
    id = dynamics::IdentifyAttitudeLag(data.roll, data.pitch, data.period_s);
  } catch (const std::invalid_argument& e) {
    err << "skyshield identify: " << path << ": " << e.what() << '\n';
    return kExitFailure;
  }
  const char* attitude = from_trace ? (options.truth ? "truth" : "estimate") : "estimate";
  if (options.json) {
    out << nlohmann::json{{"source", path},
                          {"kind", from_trace ? "trace" : "recording"},
                          {"attitude", attitude},
                          {"period_s", id.period_s},
                          {"steps", data.steps},
                          {"skipped_steps", data.skipped_steps},
                          {"roll", FitJson(id.roll)},
                          {"pitch", FitJson(id.pitch)},
                          {"pooled", FitJson(id.pooled)}}
               .dump(2)
        << '\n';
    return kExitOk;
  }
  out << "skyshield identify: " << path << " (" << (from_trace ? "trace" : "recording") << ", " << attitude
      << " attitude), T = " << id.period_s << " s, " << data.steps << " steps, " << data.skipped_steps
      << " without a transition\n"
      << "model theta[k+1] = a theta[k] + (1 - a) theta_c[k], a = exp(-T/tau); free fit theta[k+1] = a theta[k] + "
         "b theta_c[k]\n"
      << "axis      tau_ms [95 % interval]         a   free_a   free_b    1 - a residual_rad  samples\n";
  PrintFitRow(out, "roll", id.roll);
  PrintFitRow(out, "pitch", id.pitch);
  PrintFitRow(out, "pooled", id.pooled);
  return kExitOk;
}

void AddIdentifyCommand(CLI::App& app) {
  auto options = std::make_shared<IdentifyCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "Identify the onboard attitude loop's time constant tau from a flight's trace or recording");
  auto* trace = cmd->add_option("--trace", options->trace_path, "a `skyshield fly --trace` CSV");
  auto* recording = cmd->add_option("--recording", options->recording_path,
                                    "a DDS recording (`skyshield record`, `skyshield experiment`)");
  trace->excludes(recording);
  cmd->add_flag("--truth", options->truth, "fit the trace's true attitude instead of the estimate");
  cmd->add_flag("--json", options->json, "print the fits as JSON");
  cmd->callback([options]() { throw CLI::RuntimeError(RunIdentifyCommand(*options, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
