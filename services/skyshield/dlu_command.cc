#include "dlu_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "exit_codes.h"
#include "report/dlu_replay.h"
#include "util/file_checks.h"
#include "util/input_error.h"
#include "util/json_fields.h"

namespace skyshield::cli {
namespace {

learning::State ToState(const std::vector<double>& v) {
  learning::State s;
  for (int i = 0; i < learning::kStateSize; ++i) s(i) = v[i];
  return s;
}

}  // namespace

int RunDluCommand(const DluCommandOptions& options, std::istream& in, std::ostream& out,
                  std::ostream& err) {
  const std::string name = options.input == "-" ? "<stdin>" : options.input;
  report::DluReplayConfig config;
  try {
    if (!options.config_path.empty()) {
      try {
        util::RequireReadableFile(options.config_path);
      } catch (const util::InputError& e) {
        err << "skyshield dlu: --config " << e.what() << '\n';
        return kExitBadInput;
      }
      std::ifstream file(options.config_path);
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(file);
      } catch (const nlohmann::json::parse_error& e) {
        err << "skyshield dlu: " << options.config_path << ": " << util::DescribeJsonSyntaxError(e) << '\n';
        return kExitBadInput;
      }
      config = report::ParseDluReplayConfigJson(j, config);
    }
    if (options.horizon) config.dlu.horizon = *options.horizon;
    if (options.k_sigma) config.dlu.k_sigma = *options.k_sigma;
    if (options.restrictive) config.dlu.restrictive = true;
    if (options.dt_s) config.dt_s = *options.dt_s;
    if (options.mass_kg) config.mass_kg = *options.mass_kg;
    for (const auto* v : {&options.worst_case_lower, &options.worst_case_upper}) {
      if (!v->empty() && v->size() != static_cast<size_t>(learning::kStateSize)) {
        err << "skyshield dlu: --worst-case-lower/--worst-case-upper need 6 values (x y z vx vy "
               "vz), got "
            << v->size() << '\n';
        return kExitBadInput;
      }
    }
    if (!options.worst_case_lower.empty()) {
      config.dlu.worst_case_lower = ToState(options.worst_case_lower);
    }
    if (!options.worst_case_upper.empty()) {
      config.dlu.worst_case_upper = ToState(options.worst_case_upper);
    }
    config.Validate();
  } catch (const std::invalid_argument& e) {
    err << "skyshield dlu: bad configuration: " << e.what() << '\n';
    return kExitBadInput;
  }

  std::ifstream file;
  std::istream* source = &in;
  if (options.input != "-") {
    try {
      util::RequireReadableFile(options.input);
    } catch (const util::InputError& e) {
      err << "skyshield dlu: " << e.what() << '\n';
      return kExitBadInput;
    }
    file.open(options.input);
    source = &file;
  } else if (&in == &std::cin && isatty(STDIN_FILENO)) {
    err << "skyshield dlu: reading the CSV from standard input (end with Ctrl-D; --input FILE reads a file, see "
           "--help)\n";
  }
  report::DluRecording recording;
  try {
    recording = report::ParseDluCsv(*source);
  } catch (const report::CsvFormatError& e) {
    err << "skyshield dlu: " << name << ": " << e.what() << '\n';
    return kExitBadInput;
  }
  if (recording.states.empty()) {
    err << "skyshield dlu: " << name << ": no data rows (the CSV is empty or has only a header)\n";
    return kExitBadInput;
  }
  try {
    const report::DluReplayResult result = report::RunDluReplay(config, recording);
    out << report::DluReplayResultToJson(result).dump(2) << '\n';
  } catch (const std::invalid_argument& e) {
    err << "skyshield dlu: " << name << ": " << e.what() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

void AddDluCommand(CLI::App& app) {
  auto options = std::make_shared<DluCommandOptions>();
  CLI::App* dlu = app.add_subcommand(
      "dlu", "Replay the disturbance learning unit over a recorded flight (CSV) and report "
             "coverage and bound widths as JSON");
  dlu->add_option("-i,--input", options->input,
                  "CSV: x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad per step; "
                  "'-' for stdin")
      ->capture_default_str();
  dlu->add_option("-c,--config", options->config_path, "JSON configuration of the DLU replay");
  dlu->add_option("--horizon", options->horizon, "prediction horizon N in steps");
  dlu->add_option("--k", options->k_sigma, "k of the bounds mu +- k sigma");
  dlu->add_flag("--restrictive", options->restrictive, "always use the worst-case envelope");
  dlu->add_option("--worst-case-lower", options->worst_case_lower,
                  "worst-case envelope, lower corner: 6 values x y z vx vy vz per step")
      ->expected(6)
      ->delimiter(',');
  dlu->add_option("--worst-case-upper", options->worst_case_upper,
                  "worst-case envelope, upper corner: 6 values x y z vx vy vz per step")
      ->expected(6)
      ->delimiter(',');
  dlu->add_option("--dt", options->dt_s, "control period in s of the linear model");
  dlu->add_option("--mass-kg", options->mass_kg, "mass in kg of the linear model");
  dlu->callback([options]() {
    throw CLI::RuntimeError(RunDluCommand(*options, std::cin, std::cout, std::cerr));
  });
}

}  // namespace skyshield::cli
