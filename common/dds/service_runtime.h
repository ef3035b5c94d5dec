#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "dds/participant.h"
#include "util/event_loop.h"

namespace skyshield::dds {

/// Options every service takes (README "Services"): --scenario, --drone-id, --domain, --qos, --log-level,
/// --lockstep/--real-time, --rt-priority, --version.
struct ServiceOptions {
  std::string scenario_path;
  std::string drone_id = "cf1";
  int domain_id = 0;
  std::string qos = "default";   ///< default | udp_only | discovery_client | path to an XML file
  std::string log_level = "info";
  bool lockstep = true;          ///< --lockstep / --real-time
  int rt_priority = 0;           ///< --rt-priority: SCHED_FIFO priority 1–99 for the whole process (0: normal)
  bool statistics = false;       ///< --statistics: enable Fast DDS's statistics topics (Participant::Options)
  /// --security DIR: a `skyshield pki init` directory; the service uses DIR/<service>/ (README "Security").
  /// Empty: no DDS Security.
  std::string security_dir;
};

/// Adds the common options to a service's CLI11 app (with ranges: domain 0..232, drone id 1..64 chars).
void AddServiceOptions(CLI::App& app, ServiceOptions& options);

/// Adds `--qos NAME|FILE` (default, udp_only, discovery_client or an XML file; deploy/qos/) to `app`: the one
/// spelling of that option for every service and tool.
CLI::Option* AddQosOption(CLI::App& app, std::string& qos);

/// Adds `--security DIR` (a `skyshield pki init` directory) to `app`: the one spelling of that option for every
/// service and tool.
CLI::Option* AddSecurityOption(CLI::App& app, std::string& security_dir);

/// The security files of `identity` in `security_dir` (security::IdentityFilesIn), checked at the current time
/// (security::CheckIdentityFiles) before any participant exists; nothing when `security_dir` is empty.
/// @throws util::InputError naming the first missing, expired or wrongly signed file (exit 2 in every main).
std::optional<security::IdentityFiles> CheckedSecurityFiles(const std::string& security_dir, const std::string& identity);

/// SecurityProperties of CheckedSecurityFiles(security_dir, identity): what a tool adds to its participant's
/// properties for `--security DIR` (e.g. identity "record" or "top"); empty when `security_dir` is empty.
/// @throws util::InputError naming the first bad file.
std::vector<std::pair<std::string, std::string>> SecurityPropertiesFor(const std::string& security_dir, const std::string& identity);

/// Participant options for a service: its name on the bus is "skyshield.<service>.<drone_id>", with the
/// properties skyshield.service, skyshield.drone_id and skyshield.host (the machine's host name), and the
/// statistics topics when options.statistics, and with --security the service's own files from
/// DIR/<service>/ (CheckedSecurityFiles).
/// @throws std::invalid_argument if the QoS name/path is not valid; util::InputError for a bad security file.
Participant::Options ParticipantOptionsFor(const std::string& service, const ServiceOptions& options);

/// Sets spdlog's default logger to "<service>[<drone>]" at the given level.
/// @throws std::invalid_argument for an unknown level.
void ConfigureLogging(const std::string& service, const ServiceOptions& options);

/// The common main of every service: blocks SIGINT/SIGTERM first (so DDS threads never get them), parses
/// `argv` with `app`, configures logging, then calls `run` through util::RunMain, which builds the node and runs
/// its loop; a first SIGINT / SIGTERM calls the action given to `set_stop` (`run` sets it to nullptr before its node
/// goes), a second one or SIGUSR1 the emergency action (SetEmergencyStop), if any.
/// Returns 0 on a clean stop (and for --help, --version), 2 on bad arguments, options or scenario (one line on
/// stderr: util::BadInput, std::invalid_argument), 1 on a runtime failure.
int RunServiceMain(const std::string& service, CLI::App& app, ServiceOptions& options, int argc, char** argv,
                   const std::function<int(std::function<void(std::function<void()>)> set_stop)>& run);

/// The action of a second SIGINT / SIGTERM, or of SIGUSR1, in a service run by RunServiceMain (the gateway's
/// emergency stop: motors off at once); nullptr removes it (before what it refers to goes).
void SetEmergencyStop(std::function<void()> action);
/// The installed emergency action, or an empty function.
std::function<void()> EmergencyStopAction();

}  // namespace skyshield::dds
