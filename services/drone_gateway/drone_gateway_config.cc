#include "drone_gateway_config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "util/input_error.h"

namespace skyshield::drone_gateway {

DroneGatewayConfig BuildDroneGatewayConfig(const config::Scenario& scenario) {
  DroneGatewayConfig c;
  c.quadrotor = scenario.quadrotor;
  c.dt_s = scenario.control_period_s;
  c.lqr = scenario.lqr;
  c.prediction_model = scenario.prediction_model;
  c.max_steps = static_cast<uint64_t>(std::ceil(scenario.max_duration_s / scenario.control_period_s));
  c.landing_speed_mps = scenario.flight_plan.vertical_speed_mps;
  c.landing_altitude_m = scenario.flight_plan.landing_altitude_m;
  return c;
}

std::unique_ptr<SimBackend> BuildSimBackend(const config::Scenario& scenario, std::optional<std::uint64_t> seed) {
  const Eigen::Vector3d start(scenario.flight_plan.start_xy_m.x(), scenario.flight_plan.start_xy_m.y(),
                              scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z());
  return std::make_unique<SimBackend>(scenario.sim, start, seed.value_or(scenario.seeds.simulation));
}

CrazyflieBackendConfig BuildCrazyflieBackendConfig(const config::Scenario& scenario, const std::string& uri, bool lockstep) {
  const config::CrazyflieConfig block = scenario.crazyflie.value_or(config::CrazyflieConfig{});
  CrazyflieBackendConfig c;
  c.uri = uri.empty() ? block.uri : uri;
  if (c.uri.empty()) throw util::InputError("--uri", "the crazyflie backend needs a link: --uri or the scenario's crazyflie.uri");
  c.params = scenario.quadrotor;
  c.dt_s = scenario.control_period_s;
  const double period_ms = scenario.control_period_s * 1000.0;
  if (std::abs(period_ms - 10.0 * std::round(period_ms / 10.0)) > 1e-6 || period_ms < 10.0 || period_ms > 2550.0) {
    throw util::InputError("control.period_s", "the crazyflie backend logs at the control period, which must be a multiple of "
                                               "10 ms in 10..2550 ms (the log block period unit), got " + std::to_string(period_ms) + " ms");
  }
  c.client.log_period_ms = static_cast<uint32_t>(std::lround(period_ms));
  c.client.request_timeout = std::chrono::milliseconds(std::max<long>(1, std::lround(block.request_timeout_s * 1000.0)));
  c.client.toc_cache_dir = block.toc_cache_dir.empty() ? crazyflie::LogToc::DefaultCacheDir() : block.toc_cache_dir;
  crtp::ThrustModelConfig thrust;
  thrust.a = block.thrust_a;
  thrust.b = block.thrust_b;
  thrust.c = block.thrust_c;
  c.thrust_model = crtp::ThrustModel(thrust);
  c.low_battery_v = block.low_battery_v;
  c.low_battery_samples = std::max(1, static_cast<int>(std::lround(0.5 / scenario.control_period_s)));
  c.position_std_m = block.position_std_m;
  c.link_lost_after = std::chrono::milliseconds(std::lround(block.link_lost_after_s * 1000.0));
  c.state_source = block.state_source == config::CrazyflieStateSource::kMocap ? loop::StateSource::kMocap : loop::StateSource::kOnboard;
  c.setpoints_on_arrival = block.setpoints_on_arrival;
  c.tick_after_state = block.tick_after_state;
  c.lockstep = lockstep;
  return c;
}

}  // namespace skyshield::drone_gateway
