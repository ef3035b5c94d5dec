#include "sim_copter_command.h"

#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "config/scenario_loader.h"
#include "crtp_sim/copter_runner.h"
#include "exit_codes.h"
#include "radio/link_uri.h"
#include "radio/udp_link.h"
#include "util/signal_stop.h"

namespace skyshield::cli {

namespace {

const char* SupervisorName(crtp_sim::SupervisorState s) {
  switch (s) {
    case crtp_sim::SupervisorState::kIdle: return "idle";
    case crtp_sim::SupervisorState::kFlying: return "flying";
    case crtp_sim::SupervisorState::kWarningLevelOut: return "level_out";
    case crtp_sim::SupervisorState::kLocked: return "locked";
  }
  return "?";
}

const char* LockName(crtp_sim::LockReason r) {
  switch (r) {
    case crtp_sim::LockReason::kNone: return "none";
    case crtp_sim::LockReason::kWatchdog: return "watchdog";
    case crtp_sim::LockReason::kEmergencyStop: return "emergency_stop";
    case crtp_sim::LockReason::kEmergencyStopWatchdog: return "emergency_stop_watchdog";
  }
  return "?";
}

std::atomic<bool> stop_requested{false};

}  // namespace

int RunSimCopter(const SimCopterOptions& options, std::ostream& out, std::ostream& err) {
  crtp_sim::CopterConfig config;
  radio::UdpUri listen;
  try {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    listen = radio::ParseUdpUri(options.listen);
    config.sim = scenario.sim;
    config.start_position_m = Eigen::Vector3d(scenario.flight_plan.start_xy_m.x(), scenario.flight_plan.start_xy_m.y(),
                                              scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z());
    config.seed = options.seed.value_or(scenario.seeds.simulation);
    if (scenario.crazyflie) {
      config.thrust_model.a = scenario.crazyflie->thrust_a;
      config.thrust_model.b = scenario.crazyflie->thrust_b;
      config.thrust_model.c = scenario.crazyflie->thrust_c;
    }
    if (options.clock != "wall" && options.clock != "per-setpoint") {
      throw util::InputError("--clock", "wall or per-setpoint, got \"" + options.clock + "\"");
    }
    config.clock_mode = options.clock == "wall" ? crtp_sim::ClockMode::kWall : crtp_sim::ClockMode::kPerSetpoint;
    if (options.log_phase != "physics" && options.log_phase != "timer") {
      throw util::InputError("--log-phase", "physics or timer, got \"" + options.log_phase + "\"");
    }
    config.log_phase = options.log_phase == "physics" ? crtp_sim::LogPhase::kPhysics : crtp_sim::LogPhase::kTimer;
    config.Validate();
  } catch (const std::exception& e) {
    err << "skyshield sim-copter: " << e.what() << '\n';
    return kExitBadInput;
  }
  // Before any thread exists (the port's receiver), so that every thread has the signals blocked.
  util::StopOnTerminationSignals([](int) { stop_requested = true; });
  std::unique_ptr<radio::UdpCopterPort> port;
  try {
    port = std::make_unique<radio::UdpCopterPort>(listen.ipv4, listen.port);
  } catch (const std::exception& e) {
    err << "skyshield sim-copter: " << e.what() << '\n';
    return kExitBadInput;
  }
  crtp_sim::SimulatedCopter copter(config);
  err << "skyshield sim-copter: listening on " << options.listen << " (" << options.clock << " clock)" << std::endl;
  crtp_sim::CopterRunner runner(copter, *port);
  const auto started = std::chrono::steady_clock::now();
  while (!stop_requested) {
    if (options.duration_s > 0 && std::chrono::steady_clock::now() - started >= std::chrono::duration<double>(options.duration_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  runner.Stop();
  const crtp_sim::CopterSummary s = copter.Summary();
  const crtp_sim::CopterCounters& c = copter.counters();
  const crtp_sim::RunnerCounters r = runner.counters();
  nlohmann::json summary = {
      {"steps", s.steps},
      {"collided", s.collided},
      {"min_wall_clearance_m", std::isfinite(s.min_wall_clearance_m) ? s.min_wall_clearance_m : 1000.0},
      {"time_flown_s", s.time_flown_s},
      {"supervisor", SupervisorName(s.supervisor_state)},
      {"lock_reason", LockName(s.lock_reason)},
      {"packets_received", r.received},
      {"packets_sent", r.sent},
      {"send_failures", r.send_failures},
      {"setpoint_interval_ms_p50", r.setpoint_interval_ms_p50},
      {"setpoint_interval_ms_p99", r.setpoint_interval_ms_p99},
      {"setpoint_interval_ms_max", r.setpoint_interval_ms_max},
      {"setpoint_intervals", r.setpoint_intervals},
      {"malformed_packets", c.malformed_packets},
      {"unknown_packets", c.unknown_packets},
      {"rpyt_setpoints", c.rpyt_setpoints},
      {"stop_setpoints", c.stop_setpoints},
      {"emergency_stops", c.emergency_stops},
      {"log_data_packets", c.log_data_packets},
  };
  if (options.summary_path.empty()) {
    out << summary.dump() << '\n';
  } else {
    std::ofstream(options.summary_path) << summary.dump() << '\n';
  }
  return kExitOk;
}

void AddSimCopterCommand(CLI::App& app) {
  auto options = std::make_shared<SimCopterOptions>();
  CLI::App* command = app.add_subcommand("sim-copter", "a simulated Crazyflie at the CRTP protocol level, on a UDP port");
  command->add_option("-s,--scenario", options->scenario_path, "scenario file (text format)")->required();
  command->add_option("--listen", options->listen, "udp://HOST:PORT to listen on")->capture_default_str();
  command->add_option("--seed", options->seed, "simulation seed (default: the scenario's)");
  command->add_option("--clock", options->clock, "wall (as the firmware: 50 Hz physics on its own clock) or per-setpoint "
                                                 "(one step per setpoint: a lockstep test mode)")
      ->check(CLI::IsMember({"wall", "per-setpoint"}))->capture_default_str();
  command->add_option("--log-phase", options->log_phase,
                      "wall clock: log blocks run right after each physics step (physics), or one period after their "
                      "start command as the firmware's timers (timer; then a sample can be a whole period old)")
      ->check(CLI::IsMember({"physics", "timer"}))->capture_default_str();
  command->add_option("--summary", options->summary_path, "write the JSON summary here at exit (default: stdout)");
  command->add_option("--duration-s", options->duration_s, "stop after this long (default: at SIGINT / SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  command->callback([options] { throw CLI::RuntimeError(RunSimCopter(*options, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
