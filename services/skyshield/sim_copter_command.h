#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

struct SimCopterOptions {
  std::string scenario_path;
  std::string listen = "udp://127.0.0.1:19850";  ///< the copter's end: one CRTP packet per datagram
  std::optional<uint64_t> seed;                   ///< default: the scenario's simulation seed
  std::string clock = "wall";                     ///< wall (as the firmware) or per-setpoint (lockstep tests)
  std::string log_phase = "physics";              ///< wall: log blocks right after each physics step, or "timer"
  std::string summary_path;                       ///< the JSON summary at exit (default: stdout)
  double duration_s = 0;                          ///< > 0: stop after this long (default: at SIGINT / SIGTERM)
};

/// `skyshield sim-copter --scenario S [--listen udp://HOST:PORT]`: the simulated Crazyflie at the protocol level
/// (crtp_sim::SimulatedCopter, flown by the scenario's simulated drone from the flight plan's start), listening
/// for a host (the gateway's crazyflie backend, `skyshield radio check`, cflib's UDP driver). Runs until
/// SIGINT / SIGTERM or --duration-s, then writes one JSON line: steps, collision, smallest wall clearance,
/// time flown, the supervisor's state and the copter's counters. Exit 0; 2 bad options or scenario, a port that
/// cannot be bound.
int RunSimCopter(const SimCopterOptions& options, std::ostream& out, std::ostream& err);

void AddSimCopterCommand(CLI::App& app);

}  // namespace skyshield::cli
