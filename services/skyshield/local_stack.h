#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "util/process_supervisor.h"

namespace skyshield::cli {

/// The five services of one drone (DESIGN §1) as separate processes on one machine: what `skyshield up`
/// starts, and what the experiment and the integration tests fly through.
struct LocalStackOptions {
  std::string scenario_path;
  std::string drone_id = "cf1";
  int domain_id = 0;
  std::string qos = "default";
  std::string security_dir;       ///< --security DIR for every service and the recorder (empty: no DDS Security)
  /// The shield mode flown: every mode-dependent service gets it explicitly (the predictor --learned or
  /// --restrictive, the recorder --mode), whatever the scenario file says.
  config::ShieldMode mode = config::ShieldMode::kLearned;
  std::optional<uint64_t> seed;   ///< simulation seed (gateway) and policy seeds offset; default: the scenario's
  bool lockstep = true;
  int rt_priority = 0;            ///< > 0: the services run SCHED_FIFO at this priority (--rt-priority)
  std::string log_dir;            ///< one <service>.log per service; empty: a temporary directory
  std::string log_level = "info";
  std::string record_path;        ///< if set, `skyshield record` runs beside the services into this file
  std::string bin_dir;            ///< where the service executables are; empty: next to this executable
  std::vector<std::string> services = {"mission", "disturbance_predictor", "policy", "safety_verifier", "drone_gateway"};
  /// The services started on this machine (empty: all of `services`); the others run on other hosts of the same
  /// domain, and the gateway, wherever it runs, still waits for every one of `services` (README "Across machines").
  std::vector<std::string> run_here;
  /// State readers outside the stack that the gateway should wait for too (e.g. the experiment's progress
  /// monitor), on top of the services' and the recorder's.
  int extra_state_readers = 0;
  /// Extra arguments per service name (e.g. {"drone_gateway", {"--command-timeout-ms", "20"}}).
  std::map<std::string, std::vector<std::string>> extra_args;
};

/// Parses a comma-separated list of service names (`--services`), each one of `known`, no repeats.
/// @throws std::invalid_argument naming the first bad entry.
std::vector<std::string> ParseServiceList(const std::string& list, const std::vector<std::string>& known);

/// Path of a service executable: $SKYSHIELD_BIN_DIR/<name>; else, with bin_dir, <bin_dir>/<name>/<name> (a
/// build tree's services/) or <bin_dir>/<name> (an install); else the build tree's services/<name>/<name>
/// beside this executable's services/skyshield/, or <name> beside this executable.
std::string ServiceExecutable(const std::string& name, const std::string& bin_dir);

class LocalStack {
 public:
  explicit LocalStack(LocalStackOptions options);
  ~LocalStack();

  /// Starts the recorder (if any) and the services, the gateway last (it waits for the others to match).
  /// @throws std::runtime_error if an executable is missing or cannot be started.
  void Start();
  /// The command line of one service (for logs and docs).
  std::vector<std::string> ServiceArgs(const std::string& name) const;

  /// Waits until the gateway exits (the flight ended), or the timeout; returns the exits seen, the other
  /// processes' too. A service that dies does not end the wait while the gateway runs: the gateway flies its
  /// fail-safe (and lands after its fail-safe time), it is never stopped because a peer exited. Without a gateway
  /// on this host (--services), the wait ends once no service but the recorder is left.
  std::vector<util::ProcessSupervisor::Exit> WaitForFlight(std::chrono::milliseconds timeout);
  /// Whether the flight is over: the gateway exited, or (none here) every service did.
  bool FlightOver() const;
  /// Stops everything still running (recorder last, so that it sees the final samples).
  std::vector<util::ProcessSupervisor::Exit> Stop();

  util::ProcessSupervisor& supervisor() { return supervisor_; }
  const LocalStackOptions& options() const { return options_; }
  const std::string& log_dir() const { return log_dir_; }
  /// Starts (or restarts) one service by name, e.g. after a test killed it.
  void StartService(const std::string& name);

 private:
  LocalStackOptions options_;
  std::string log_dir_;
  util::ProcessSupervisor supervisor_;
  std::vector<std::string> started_;  ///< the services started on this host
};

}  // namespace skyshield::cli
