#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "config/scenario.h"

namespace skyshield::cli {

/// Options of `skyshield fly`.
struct FlyCommandOptions {
  std::string scenario_path;
  /// In-process: "lqr" (the backup controller alone). Through the services (--stack dds) the shielded
  /// learning controller flies, whatever this says.
  std::string controller = "lqr";
  /// Simulation seed; unset: the scenario's seeds.simulation (flight) or 1000 (calibration).
  std::optional<std::uint64_t> seed;
  /// CSV trace of every step (empty: none).
  std::string trace_path;
  /// > 0: calibrate the worst-case envelope over this many LQR flights (seeds seed … seed + N − 1)
  /// instead of flying once, and print the scenario's worst_case_envelope block.
  int calibrate_envelope_flights = 0;
  /// > 0: calibrate the fixed-box mode's box over this many LQR flights (seeds seed … seed + N − 1, default
  /// 2000 …: held out from the envelope's and the experiment's) to target_validity, and print the scenario's
  /// fixed_box block.
  int calibrate_fixed_box_flights = 0;
  double target_validity = 0.99;
  /// "inprocess" (the simulation and the controller in this process) or "dds" (through the five services).
  std::string stack = "inprocess";
  /// --stack dds: shield mode, DDS domain, timing, recording and logs.
  std::optional<config::ShieldMode> mode;  ///< unset: the scenario's mode
  int domain_id = 0;
  bool real_time = false;
  int rt_priority = 0;
  std::string record_path;
  std::string log_dir;
  std::string qos = "default";  ///< --stack dds: QoS profile (default, udp_only or an XML file)
  std::string security_dir;     ///< --stack dds: --security DIR for the services and the recorder
  /// --stack dds: the services started here (comma-separated; empty: all five). The gateway and the recorder
  /// must be among them (the summary is computed from the recording); the others run on other hosts.
  std::string services;
  /// --stack dds: the gateway's backend ("sim", "crazyflie"; empty: the gateway's default, from the scenario) and
  /// the Crazyflie's link (empty: the scenario's crazyflie.uri).
  std::string backend;
  std::string uri;
};

/// The first line of the CSV trace (one row per control step, written by RunFlyCommand).
extern const char* const kFlyTraceHeader;

/// Flies the scenario in-process and writes the JSON summary to `out` (README "skyshield fly"), or,
/// with calibrate_envelope_flights > 0, the calibrated worst_case_envelope block, with calibrate_fixed_box_flights
/// > 0 the calibrated fixed_box block.
/// Exit codes: 0 the flight completed without collision (every calibration flight did); 1 it
/// collided or did not complete; 2 bad input (scenario, trace file, options), one line on `err`
/// naming the file and the line:column or the field path.
int RunFlyCommand(const FlyCommandOptions& options, std::ostream& out, std::ostream& err);

/// `skyshield fly --scenario FILE [--controller lqr] [--seed S] [--trace FILE.csv]
///                [--calibrate-envelope N] [--calibrate-fixed-box N [--target-validity V]]`. The callback throws CLI::RuntimeError carrying the
///                exit
/// code.
void AddFlyCommand(CLI::App& app);

}  // namespace skyshield::cli

