#include "up_command.h"

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "exit_codes.h"
#include "local_stack.h"
#include "mode_option.h"
#include "stack_security.h"
#include "stop_request.h"

namespace skyshield::cli {
namespace {

struct UpOptions {
  LocalStackOptions stack;
  std::string services;  ///< --services: the ones started here (empty: all)
  std::optional<config::ShieldMode> mode;  ///< unset: the scenario's
  int64_t seed = -1;
  double timeout_s = 3600.0;
};

int RunUp(const UpOptions& options) {
  LocalStackOptions stack_options = options.stack;
  if (options.seed >= 0) stack_options.seed = static_cast<uint64_t>(options.seed);
  try {
    if (!options.services.empty()) stack_options.run_here = ParseServiceList(options.services, stack_options.services);
    const config::Scenario scenario = config::LoadScenarioFile(stack_options.scenario_path);
    stack_options.mode = options.mode ? *options.mode : scenario.mode;
    scenario.RequireFixedBoxFor(stack_options.mode);
    CheckStackSecurityFiles(stack_options);
  } catch (const std::exception& e) {
    std::cerr << "skyshield up: " << e.what() << '\n';
    return kExitBadInput;
  }
  WatchStopSignals();

  LocalStack stack(stack_options);
  try {
    stack.Start();
  } catch (const std::exception& e) {
    std::cerr << "skyshield up: " << e.what() << '\n';
    stack.Stop();
    return kExitFailure;
  }
  std::cerr << "skyshield up: " << (stack_options.run_here.empty() ? stack_options.services.size() : stack_options.run_here.size())
            << " services on domain " << stack_options.domain_id
            << ", logs in " << stack.log_dir() << '\n';

  std::vector<util::ProcessSupervisor::Exit> early;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.timeout_s);
  bool flight_over = false;
  while (!StopRequested() && !flight_over && std::chrono::steady_clock::now() < deadline) {
    const auto exits = stack.WaitForFlight(std::chrono::milliseconds(200));
    for (const auto& exit : exits) {
      early.push_back(exit);
      // A peer that died is reported (the run fails) but the gateway keeps flying: its fail-safe, then landing.
      if (exit.name != "record" && exit.name != "drone_gateway") {
        std::cerr << "skyshield up: " << exit.name << " exited (status " << exit.status
                  << "); the gateway flies on (fail-safe, then it lands)\n";
      }
    }
    flight_over = stack.FlightOver();
  }
  const bool interrupted = StopRequested();
  const bool timed_out = !interrupted && !flight_over;
  const auto stopped = stack.Stop();

  // A clean run: the gateway ended the flight with status 0, and every other process stopped on our request
  // with status 0. Anything that exited on its own (other than the gateway) or with a non-zero status failed.
  bool failed = timed_out;
  nlohmann::json services = nlohmann::json::array();
  for (const auto& exit : early) {
    const bool ok = (exit.name == "drone_gateway" || exit.name == "record") && exit.status == 0;
    failed = failed || !ok;
    services.push_back({{"name", exit.name}, {"status", exit.status}, {"signaled", exit.signaled}, {"exited_by_itself", true}});
  }
  for (const auto& exit : stopped) {
    failed = failed || exit.status != 0;
    services.push_back({{"name", exit.name}, {"status", exit.status}, {"signaled", exit.signaled}, {"exited_by_itself", false}});
  }
  const std::string result = interrupted ? "interrupted" : timed_out ? "timeout" : failed ? "failed" : "flight_finished";
  std::cout << nlohmann::json{{"result", result}, {"log_dir", stack.log_dir()}, {"services", services}}.dump() << '\n';
  if (interrupted) return failed ? kExitFailure : kExitOk;
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

void AddUpCommand(CLI::App& app) {
  auto options = std::make_shared<UpOptions>();
  CLI::App* up = app.add_subcommand("up", "Start the five services of one drone locally and supervise them");
  up->add_option("--scenario", options->stack.scenario_path, "scenario file")->required()->check(CLI::ExistingFile);
  AddShieldModeOption(*up, options->mode, "learned (DLU bounds, dlu.bound_rule), restrictive (worst case), fixed_box (the scenario's fixed_box) or learned_calibrated (DLU bounds, bound rule CALIBRATED); default: the scenario's mode");
  up->add_option("--seed", options->seed, "simulation seed (default: the scenario's)")->check(CLI::Range(int64_t{0}, INT64_MAX));
  up->add_option("--domain", options->stack.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  up->add_option("--drone-id", options->stack.drone_id, "drone id")->capture_default_str();
  dds::AddQosOption(*up, options->stack.qos);
  dds::AddSecurityOption(*up, options->stack.security_dir);
  up->add_flag("--lockstep,!--real-time", options->stack.lockstep, "lockstep (default) or 50 Hz real time");
  up->add_option("--rt-priority", options->stack.rt_priority, "run the services SCHED_FIFO at this priority (root)")
      ->check(CLI::Range(0, 99));
  up->add_option("--log-dir", options->stack.log_dir, "directory for the services' logs (default: a new temporary one)");
  up->add_option("--log-level", options->stack.log_level, "services' log level")->capture_default_str();
  up->add_option("--record", options->stack.record_path, "also record every topic into this file");
  up->add_option("--timeout-s", options->timeout_s, "give up after this long")->check(CLI::PositiveNumber)->capture_default_str();
  up->add_option("--services", options->services,
                 "the services started here, comma-separated (default: all five); the others run on other hosts of the "
                 "domain, and the gateway waits for all five (README \"Across machines\")");
  up->callback([options]() { throw CLI::RuntimeError(RunUp(*options)); });
}

}  // namespace skyshield::cli
