#include "drone_gateway_config.h"

#include <cmath>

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

}  // namespace skyshield::drone_gateway
