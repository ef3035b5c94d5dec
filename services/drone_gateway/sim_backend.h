#pragma once

#include <cstdint>

#include "drone_backend.h"
#include "sim/simulated_drone.h"

namespace skyshield::drone_gateway {

/// The simulated Crazyflie (common/sim, DESIGN §6) as a gateway backend: a real backend, not a mock of the
/// shield: the whole stack flies it exactly as it would fly the hardware.
class SimBackend final : public DroneBackend {
 public:
  /// @throws std::invalid_argument as sim::SimulatedDrone.
  SimBackend(const sim::SimConfig& config, const Eigen::Vector3d& start_position_m, std::uint64_t seed);
  loop::StateSample Measure() const override;
  dynamics::Input Apply(const dynamics::Input& u) override;
  std::optional<loop::TruthSample> Truth() const override;
  bool collided() const override { return drone_.truth().collided; }
  std::string name() const override { return "sim"; }

 private:
  sim::SimulatedDrone drone_;
};

}  // namespace skyshield::drone_gateway
