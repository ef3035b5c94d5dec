#pragma once

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

struct RadioCheckOptions {
  std::string uri;            ///< radio://… or udp://…
  double seconds = 2.0;       ///< how long to read the log stream after connecting
  std::string toc_cache_dir;  ///< empty: the gateway's default cache directory
  int echoes = 200;           ///< link echoes to time (the radio's round trip, p50 / p99), one after another
};

/// `skyshield radio check --uri URI`: the props-off check of the first flight (README "Flying a real Crazyflie"):
/// connects as the gateway does (link check, versions, log TOC, log blocks, parameters), reads the state and
/// battery for `seconds` without sending a single setpoint, and prints one JSON line (firmware, TOC, samples per
/// second, the last state, battery, link statistics, and the round trip of `echoes` link echoes sent one after
/// another, p50 / p99 / max and how many were lost). Exit 0 connected and samples came; 2 bad URI, absent or
/// busy device, a copter that does not answer (one line naming the URI and the step); 1 no samples.
int RunRadioCheck(const RadioCheckOptions& options, std::ostream& out, std::ostream& err);

/// `skyshield radio scan`: every Crazyradio and the copters that answer on it (radio::ScanForCopters).
int RunRadioScan(std::ostream& out, std::ostream& err);

struct EstopOptions {
  std::string uri;  ///< send the emergency stop over this link (the radio must be free: no gateway holds it)
  int pid = 0;      ///< or signal this drone gateway (SIGUSR1: it sends the emergency stop over its own link)
};

/// `skyshield estop (--uri URI | --pid PID)`: motors off at once, locked until the copter is rebooted.
int RunEstop(const EstopOptions& options, std::ostream& out, std::ostream& err);

/// `skyshield radio scan|check` and `skyshield estop`.
void AddRadioCommands(CLI::App& app);

}  // namespace skyshield::cli
