#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <string>

#include "config/scenario.h"
#include "crazyflie_backend.h"
#include "drone_gateway_core.h"
#include "sim_backend.h"

namespace skyshield::drone_gateway {

/// The scenario's part of the gateway's configuration: quadrotor and U, control period, LQR weights (the local
/// fail-safe) and max_steps = ceil(max_duration_s / control_period_s). The rest (drone id, timing mode, command
/// timeout, whether a step waits for its goal) comes from the command line and keeps its default here.
DroneGatewayConfig BuildDroneGatewayConfig(const config::Scenario& scenario);

/// The scenario's simulated drone: its world, field and sensors, resting on the floor at the flight plan's
/// start, seeded with `seed` (default: the scenario's simulation seed).
/// @throws std::invalid_argument as sim::SimulatedDrone.
std::unique_ptr<SimBackend> BuildSimBackend(const config::Scenario& scenario, std::optional<std::uint64_t> seed = std::nullopt);

/// The Crazyflie backend's configuration from the scenario's `crazyflie` block (defaults where absent) and U, the
/// control period and the log period from the scenario; `uri` overrides the block's (required without a block).
/// @throws util::InputError naming `--uri` if neither gives a URI.
CrazyflieBackendConfig BuildCrazyflieBackendConfig(const config::Scenario& scenario, const std::string& uri, bool lockstep);

}  // namespace skyshield::drone_gateway
