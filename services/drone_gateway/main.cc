// drone_gateway: owns the drone (the simulated Crazyflie by default), publishes `state` and `truth`, applies
// `command` or its own fail-safe (DESIGN §1–2).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "drone_gateway_config.h"
#include "drone_gateway_node.h"
#include "radio/link_faults_text.h"
#include "util/input_error.h"

namespace skyshield::drone_gateway {
namespace {

/// Connects to the Crazyflie; a link that cannot be opened or a copter that does not answer is the user's
/// setup (exit 2, naming the URI and the step), not a crash.
std::unique_ptr<DroneBackend> OpenCrazyflie(const CrazyflieBackendConfig& config) {
  try {
    std::unique_ptr<radio::CrtpLink> link = radio::OpenLink(config.uri);
    // Test-only (README "Flying a real Crazyflie"): loss, delay and reordering injected at the link.
    if (const char* faults = std::getenv("SKYSHIELD_TEST_LINK_FAULTS"); faults != nullptr && *faults != '\0') {
      radio::LinkFaultsSetting setting;
      try {
        setting = radio::ParseLinkFaults(faults);
      } catch (const std::invalid_argument& e) {
        throw util::BadInput(std::string("SKYSHIELD_TEST_LINK_FAULTS: ") + e.what());
      }
      spdlog::warn("test fault hook: link faults {} on {}", faults, config.uri);
      link = std::make_unique<radio::FaultyLink>(std::move(link), setting.faults, setting.seed);
    }
    auto drone = std::make_unique<CrazyflieBackend>(config, std::move(link));
    if (config.lockstep && !drone->connect_report().sim_truth) {
      throw util::BadInput(config.uri + ": lockstep needs a simulated copter in its per-setpoint mode (`skyshield sim-copter "
                           "--clock per-setpoint`); fly a real Crazyflie with --real-time");
    }
    return drone;
  } catch (const radio::LinkError& e) {
    throw util::BadInput(e.what());
  } catch (const crazyflie::ConnectError& e) {
    throw util::BadInput(config.uri + ": " + e.what());
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield drone gateway: the drone (simulated by default) and its local fail-safe"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  const DroneGatewayConfig config_defaults;
  const DroneGatewayNodeOptions node_defaults;
  std::string backend;
  int64_t seed = -1;
  int wait_readers = node_defaults.wait_for_state_readers;
  int startup_settle_ms = static_cast<int>(node_defaults.startup_settle.count());
  int command_timeout_ms = static_cast<int>(config_defaults.lockstep_command_timeout.count());
  std::vector<std::string> wait_for = node_defaults.wait_for_services;
  double failsafe_land_after_s = config_defaults.failsafe_land_after_s;
  std::string uri;
  app.add_option("--backend", backend,
                 "drone backend: sim (the simulated drone), or crazyflie (over --uri or the scenario's crazyflie block); "
                 "default: crazyflie when the scenario has a crazyflie block, else sim")
      ->check(CLI::IsMember({"sim", "crazyflie"}));
  app.add_option("--uri", uri, "the crazyflie backend's link: radio://N/CH/RATE/ADDRESS or udp://HOST:PORT (overrides the scenario's)");
  app.add_option("--seed", seed, "simulation seed (default: the scenario's)")->check(CLI::Range(int64_t{0}, INT64_MAX));
  app.add_option("--wait-readers", wait_readers, "state readers to wait for before state(0)")->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--command-timeout-ms", command_timeout_ms, "lockstep: wait for command(k) before the fail-safe acts")
      ->check(CLI::Range(1, 60000))->capture_default_str();
  app.add_option("--wait-for", wait_for, "services whose readiness (health) state(0) waits for; 'none' for none")
      ->delimiter(',')->capture_default_str();
  app.add_option("--failsafe-land-after-s", failsafe_land_after_s,
                 "land after this long of consecutive fail-safe steps (0: never)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  app.add_option("--startup-settle-ms", startup_settle_ms, "after the waits, before state(0): let every writer finish matching")
      ->check(CLI::Range(0, 10000))->capture_default_str();

  return dds::RunServiceMain("drone_gateway", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    const bool wait_for_none = wait_for.size() == 1 && wait_for[0] == "none";
    DroneGatewayConfig config = BuildDroneGatewayConfig(scenario);
    config.drone_id = options.drone_id;
    config.mode = options.lockstep ? TimingMode::kLockstep : TimingMode::kRealTime;
    config.lockstep_command_timeout = std::chrono::milliseconds(command_timeout_ms);
    config.failsafe_land_after_s = failsafe_land_after_s;
    // A stack of this project always has a mission (it publishes a goal every step); a test stack without one
    // passes --wait-for none and flies on the command timeout's terms as before.
    config.lockstep_wait_for_goal = !wait_for_none && std::find(wait_for.begin(), wait_for.end(), "mission") != wait_for.end();
    DroneGatewayNodeOptions node_options;
    node_options.wait_for_state_readers = wait_readers;
    node_options.startup_settle = std::chrono::milliseconds(startup_settle_ms);
    node_options.wait_for_services = wait_for_none ? std::vector<std::string>{} : wait_for;
    if (backend.empty()) backend = scenario.crazyflie || !uri.empty() ? "crazyflie" : "sim";
    std::unique_ptr<DroneBackend> drone;
    if (backend == "crazyflie") {
      drone = OpenCrazyflie(BuildCrazyflieBackendConfig(scenario, uri, options.lockstep));
    } else {
      if (!uri.empty()) throw util::InputError("--uri", "only the crazyflie backend has a link (got --backend sim)");
      drone = BuildSimBackend(scenario, seed >= 0 ? std::optional<uint64_t>(static_cast<uint64_t>(seed)) : std::nullopt);
    }

    DroneGatewayNode node(dds::ParticipantOptionsFor("drone_gateway", options), std::move(config), std::move(drone), node_options);
    // SIGTERM / SIGINT: land, then exit (a supervisor's SIGKILL after its grace still ends it).
    set_stop([&node] { node.LandAndStop(); });
    // A second SIGINT / SIGTERM, or SIGUSR1 (`skyshield estop --pid`): motors off at once.
    dds::SetEmergencyStop([&node] { node.EmergencyStop(); });
    const int code = node.Run();
    dds::SetEmergencyStop(nullptr);
    set_stop(nullptr);  // the node is about to go
    return code;
  });
}

}  // namespace
}  // namespace skyshield::drone_gateway

int main(int argc, char** argv) { return skyshield::drone_gateway::Main(argc, argv); }
