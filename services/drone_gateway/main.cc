// drone_gateway: owns the drone (the simulated Crazyflie by default), publishes `state` and `truth`, applies
// `command` or its own fail-safe (DESIGN §1–2).
#include <algorithm>
#include <cmath>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "drone_gateway_node.h"
#include "sim_backend.h"

namespace skyshield {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield drone gateway: the drone (simulated by default) and its local fail-safe"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  std::string backend = "sim";
  int64_t seed = -1;
  int wait_readers = 4;
  int startup_settle_ms = static_cast<int>(drone_gateway::DroneGatewayNodeOptions{}.startup_settle.count());
  int command_timeout_ms = static_cast<int>(drone_gateway::DroneGatewayConfig{}.lockstep_command_timeout.count());
  std::vector<std::string> wait_for = drone_gateway::DroneGatewayNodeOptions{}.wait_for_services;
  app.add_option("--backend", backend, "drone backend")->check(CLI::IsMember({"sim"}))->capture_default_str();
  app.add_option("--seed", seed, "simulation seed (default: the scenario's)")->check(CLI::Range(int64_t{0}, INT64_MAX));
  app.add_option("--wait-readers", wait_readers, "state readers to wait for before state(0)")->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--command-timeout-ms", command_timeout_ms, "lockstep: wait for command(k) before the fail-safe acts")
      ->check(CLI::Range(1, 60000))->capture_default_str();
  app.add_option("--wait-for", wait_for, "services whose readiness (health) state(0) waits for; 'none' for none")
      ->delimiter(',')->capture_default_str();
  app.add_option("--startup-settle-ms", startup_settle_ms, "after the waits, before state(0): let every writer finish matching")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  return dds::RunServiceMain("drone_gateway", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    drone_gateway::DroneGatewayConfig config;
    config.drone_id = options.drone_id;
    config.mode = options.lockstep ? drone_gateway::TimingMode::kLockstep : drone_gateway::TimingMode::kRealTime;
    config.quadrotor = scenario.quadrotor;
    config.dt_s = scenario.control_period_s;
    config.lqr = scenario.lqr;
    config.lockstep_command_timeout = std::chrono::milliseconds(command_timeout_ms);
    // A stack of this project always has a mission (it publishes a goal every step); a test stack without one
    // passes --wait-for none and flies on the command timeout's terms as before.
    config.lockstep_wait_for_goal = !(wait_for.size() == 1 && wait_for[0] == "none") &&
                                    std::find(wait_for.begin(), wait_for.end(), "mission") != wait_for.end();
    config.max_steps = static_cast<uint64_t>(std::ceil(scenario.max_duration_s / scenario.control_period_s));
    const Eigen::Vector3d start(scenario.flight_plan.start_xy_m.x(), scenario.flight_plan.start_xy_m.y(),
                                scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z());
    const uint64_t sim_seed = seed >= 0 ? static_cast<uint64_t>(seed) : scenario.seeds.simulation;
    auto sim = std::make_unique<drone_gateway::SimBackend>(scenario.sim, start, sim_seed);
    drone_gateway::DroneGatewayNodeOptions node_options;
    node_options.wait_for_state_readers = wait_readers;
    node_options.startup_settle = std::chrono::milliseconds(startup_settle_ms);
    node_options.wait_for_services = wait_for.size() == 1 && wait_for[0] == "none" ? std::vector<std::string>{} : wait_for;
    drone_gateway::DroneGatewayNode node(dds::ParticipantOptionsFor("drone_gateway", options), config, std::move(sim),
                                         node_options);
    set_stop([&node] { node.Stop(); });
    return node.Run();
  });
}

}  // namespace
}  // namespace skyshield

int main(int argc, char** argv) { return skyshield::Main(argc, argv); }
