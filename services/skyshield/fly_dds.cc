#include "fly_dds.h"

#include <algorithm>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario_loader.h"
#include "dds/recording_codec.h"
#include "exit_codes.h"
#include "local_stack.h"
#include "metrics/flight_metrics.h"
#include "mission/flight_plan.h"
#include "report/summary_json.h"
#include "stack_security.h"
#include "stop_request.h"
#include "util/input_error.h"

namespace skyshield::cli {

using dds::LoadValidatedRecording;
using loop::TimedSample;
using metrics::ComputeFlightMetrics;
using metrics::FlightMetrics;
using metrics::LoadedRecording;
using report::FlightMetricsToJson;

namespace {

// How the gateway says the flight ended: the "finished=<reason>" of its last health report in the recording
// (what the recorder's stop rule reads), e.g. "plan_complete", "landed after stop requested", "landed after 100
// fail-safe steps"; "unreported" when none was recorded (a gateway that died without its last report).
std::string GatewayEnd(const std::vector<TimedSample>& samples, const std::string& drone_id) {
  std::string end = "unreported";
  for (const TimedSample& timed : samples) {
    const auto* health = std::get_if<loop::HealthSample>(&timed.sample);
    if (health == nullptr || health->report.service != "drone_gateway" || health->report.drone_id != drone_id) continue;
    const std::string& detail = health->report.detail;
    const auto at = detail.find("finished=");
    if (at == std::string::npos) continue;
    end = detail.substr(at + std::string("finished=").size());
    const auto rejected = end.find(" rejected: ");  // what follows the reason in the detail line
    if (rejected != std::string::npos) end.resize(rejected);
    const auto appended = end.find("; ");  // what every service's node appends (dds::ServiceNode::PublishHealth)
    if (appended != std::string::npos) end.resize(appended);
  }
  return end;
}

// The same from the gateway's own log (its last line, "drone gateway stopped after N steps (<reason>): ..."),
// for a recording that lacks the report: the recorder may stop at the plan's end before it arrives, and health
// is best effort. Empty if the log has no such line.
std::string GatewayEndFromLog(const std::string& log_path) {
  std::ifstream log(log_path);
  const std::string marker = "drone gateway stopped after ";
  std::string line, end;
  while (std::getline(log, line)) {
    const auto at = line.find(marker);
    if (at == std::string::npos) continue;
    const auto open = line.find(" steps (", at);
    const auto close = line.find("): ", open == std::string::npos ? at : open);
    if (open == std::string::npos || close == std::string::npos) continue;
    end = line.substr(open + 8, close - open - 8);
  }
  return end;
}

}  // namespace

int RunFlyThroughServices(const FlyCommandOptions& options, std::ostream& out, std::ostream& err) {
  config::Scenario scenario;
  try {
    scenario = config::LoadScenarioFile(options.scenario_path);
  } catch (const std::exception& e) {
    err << "skyshield fly: " << e.what() << '\n';
    return kExitBadInput;
  }
  LocalStackOptions stack_options;
  stack_options.scenario_path = options.scenario_path;
  stack_options.domain_id = options.domain_id;
  stack_options.mode = options.mode ? *options.mode : scenario.mode;
  try {
    scenario.RequireFixedBoxFor(stack_options.mode);
  } catch (const std::exception& e) {
    err << "skyshield fly: " << options.scenario_path << ": " << e.what() << '\n';
    return kExitBadInput;
  }
  stack_options.qos = options.qos;
  stack_options.security_dir = options.security_dir;
  if (!options.services.empty()) {
    try {
      stack_options.run_here = ParseServiceList(options.services, stack_options.services);
    } catch (const std::invalid_argument& e) {
      err << "skyshield fly: " << e.what() << '\n';
      return kExitBadInput;
    }
    if (std::find(stack_options.run_here.begin(), stack_options.run_here.end(), "drone_gateway") == stack_options.run_here.end()) {
      err << "skyshield fly: --services must include drone_gateway (the flight's summary comes from beside it)\n";
      return kExitBadInput;
    }
  }
  if (!options.uri.empty() && options.backend == "sim") {
    err << "skyshield fly: --uri is the crazyflie backend's link (got --backend sim)\n";
    return kExitBadInput;
  }
  auto& gateway_args = stack_options.extra_args["drone_gateway"];
  if (!options.backend.empty()) gateway_args.insert(gateway_args.end(), {"--backend", options.backend});
  if (!options.uri.empty()) gateway_args.insert(gateway_args.end(), {"--uri", options.uri});
  stack_options.seed = options.seed;
  stack_options.lockstep = !options.real_time;
  stack_options.rt_priority = options.rt_priority;
  stack_options.log_dir = options.log_dir;
  if (stack_options.log_dir.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "skyshield-fly-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      err << "skyshield fly: cannot create a temporary directory\n";
      return kExitFailure;
    }
    stack_options.log_dir = pattern;
  }
  const std::string recording_path =
      options.record_path.empty() ? stack_options.log_dir + "/flight.skyrec" : options.record_path;
  stack_options.record_path = recording_path;
  try {
    CheckStackSecurityFiles(stack_options);
  } catch (const util::BadInput& e) {
    err << "skyshield fly: " << e.what() << '\n';
    return kExitBadInput;
  }
  LocalStack stack(stack_options);
  try {
    stack.Start();
  } catch (const std::exception& e) {
    err << "skyshield fly: " << e.what() << '\n';
    return kExitFailure;
  }
  // Lockstep runs as fast as the loop allows; real time takes the flight's own duration.
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(scenario.max_duration_s * (options.real_time ? 1.5 : 1.0) + 60.0));
  const auto started = std::chrono::steady_clock::now();
  // Until the gateway ends the flight, the time limit, or the operator's stop request (stop_request.h).
  std::vector<util::ProcessSupervisor::Exit> exits;
  bool flight_over = false;
  while (!flight_over && !StopRequested() && std::chrono::steady_clock::now() - started < timeout) {
    for (const auto& exit : stack.WaitForFlight(std::chrono::milliseconds(200))) exits.push_back(exit);
    flight_over = stack.FlightOver();
  }
  const bool interrupted = !flight_over && StopRequested();
  if (interrupted) err << "skyshield fly: stop requested; stopping the services (the gateway lands)\n";
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // The gateway ends the flight; the recorder may stop first (it saw the gateway's last state).
  bool gateway_finished = false;
  bool services_ok = true;
  int gateway_exit_status = -1;  // still running at the timeout (then stopped below)
  for (const auto& exit : exits) {
    if (exit.name == "drone_gateway") {
      gateway_finished = true;
      gateway_exit_status = exit.status;
    }
    services_ok = services_ok && exit.status == 0;
  }
  services_ok = services_ok && gateway_finished;
  for (const auto& exit : stack.Stop()) services_ok = services_ok && exit.status == 0;

  LoadedRecording loaded;
  try {
    loaded = LoadValidatedRecording(recording_path, scenario);
  } catch (const std::exception& e) {
    err << "skyshield fly: no readable recording: " << e.what() << " (logs in " << stack.log_dir() << ")\n";
    return kExitFailure;
  }
  const std::vector<TimedSample>& samples = loaded.samples;
  const FlightMetrics metrics = ComputeFlightMetrics(samples, mission::FlightPlan(scenario.flight_plan).plan_length());
  nlohmann::json summary = FlightMetricsToJson(metrics);
  summary["scenario"] = scenario.name;
  summary["stack"] = "dds";
  summary["mode"] = config::ShieldModeName(stack_options.mode);
  summary["timing"] = options.real_time ? "real_time" : "lockstep";
  summary["backend"] = !options.backend.empty() ? options.backend : (scenario.crazyflie || !options.uri.empty() ? "crazyflie" : "sim");
  summary["seed"] = options.seed ? *options.seed : scenario.seeds.simulation;
  summary["services_ok"] = services_ok;
  summary["interrupted"] = interrupted;
  std::string gateway_end = GatewayEnd(samples, stack_options.drone_id);
  if (gateway_end == "unreported") {
    const std::string from_log = GatewayEndFromLog(stack.log_dir() + "/drone_gateway.log");
    if (!from_log.empty()) gateway_end = from_log;
  }
  summary["gateway_end"] = gateway_end;
  summary["gateway_exit_status"] = gateway_exit_status;
  // Wall time from the services' start to the gateway's exit (includes discovery, about a second).
  summary["wall_time_s"] = wall_s;
  summary["steps_per_s"] = wall_s > 0.0 ? static_cast<double>(metrics.steps) / wall_s : 0.0;
  summary["recording"] = recording_path;
  summary["rejected_samples"] = loaded.rejected;
  summary["undecodable_samples"] = loaded.undecodable;
  summary["log_dir"] = stack.log_dir();
  out << summary.dump() << '\n';
  // A flight the gateway ended before its plan (a stop request, its fail-safe landing, a crash) says so.
  if (gateway_end != "plan_complete") {
    err << "skyshield fly: the gateway ended the flight before its plan: " << gateway_end << " (after " << metrics.steps
        << " steps; exit status " << gateway_exit_status << ", log in " << stack.log_dir() << ")\n";
  }
  return metrics.completed && services_ok ? kExitOk : kExitFailure;
}

}  // namespace skyshield::cli
