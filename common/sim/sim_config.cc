#include "sim/sim_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::sim {
namespace {

constexpr double kMaxSubstepS = 1.0 / 500.0;

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("SimConfig: ") + name +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

}  // namespace

void SimConfig::Validate() const {
  quadrotor.Validate();
  field.Validate();
  RequirePositive(control_period_s, "control_period_s");
  if (drone.substeps_per_period < 1) {
    throw std::invalid_argument("SimConfig: substeps_per_period must be >= 1, got " +
                                std::to_string(drone.substeps_per_period));
  }
  if (SubstepS() > kMaxSubstepS * (1.0 + 1e-12)) {
    throw std::invalid_argument("SimConfig: the RK4 substep " + std::to_string(SubstepS()) +
                                " s is longer than 1/500 s (raise substeps_per_period)");
  }
  if (drone.mocap_period_substeps < 1 ||
      drone.substeps_per_period % drone.mocap_period_substeps != 0) {
    throw std::invalid_argument("SimConfig: mocap_period_substeps must be >= 1 and divide " +
                                std::to_string(drone.substeps_per_period) + ", got " +
                                std::to_string(drone.mocap_period_substeps));
  }
  RequirePositive(drone.attitude_time_constant_s, "attitude_time_constant_s");
  RequirePositive(drone.max_touchdown_speed_mps, "max_touchdown_speed_mps");
  if (!std::isfinite(drone.mocap_noise_std_m) || drone.mocap_noise_std_m < 0.0) {
    throw std::invalid_argument("SimConfig: mocap_noise_std_m must be finite and >= 0, got " +
                                std::to_string(drone.mocap_noise_std_m));
  }
  if (!std::isfinite(drone.attitude_noise_std_rad) || drone.attitude_noise_std_rad < 0.0) {
    throw std::invalid_argument("SimConfig: attitude_noise_std_rad must be finite and >= 0, got " +
                                std::to_string(drone.attitude_noise_std_rad));
  }
  estimator.Validate();
  if (!drone.footprint_half_extents_m.allFinite() ||
      (drone.footprint_half_extents_m.array() <= 0.0).any()) {
    throw std::invalid_argument("SimConfig: footprint_half_extents_m must be finite and > 0");
  }
}

}  // namespace skyshield::sim
