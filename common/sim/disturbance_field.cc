#include "sim/disturbance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/prism_distance.h"

namespace skyshield::sim {

void DisturbanceFieldConfig::Validate() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("DisturbanceFieldConfig: " + what);
  };
  require(std::isfinite(wall_decay_length_m) && wall_decay_length_m > 0.0,
          "wall_decay_length_m must be finite and > 0, got " + std::to_string(wall_decay_length_m));
  require(std::isfinite(wall_mean_accel_mps2),
          "wall_mean_accel_mps2 must be finite, got " + std::to_string(wall_mean_accel_mps2));
  require(calm_turbulence_std_mps2.allFinite() && (calm_turbulence_std_mps2.array() >= 0.0).all(),
          "calm_turbulence_std_mps2 must be finite and >= 0");
  require(wall_turbulence_std_mps2.allFinite() && (wall_turbulence_std_mps2.array() >= 0.0).all(),
          "wall_turbulence_std_mps2 must be finite and >= 0");
  require(std::isfinite(turbulence_correlation_time_s) && turbulence_correlation_time_s > 0.0,
          "turbulence_correlation_time_s must be finite and > 0, got " +
              std::to_string(turbulence_correlation_time_s));
  require(std::isfinite(rotor_radius_m) && rotor_radius_m > 0.0,
          "rotor_radius_m must be finite and > 0, got " + std::to_string(rotor_radius_m));
}

DisturbanceField::DisturbanceField(const DisturbanceFieldConfig& config, World world,
                                   std::uint64_t seed)
    : config_(config), world_(std::move(world)), gaussian_(seed) {
  config_.Validate();
  for (int i = 0; i < 3; ++i) eta_(i) = gaussian_.Next();  // stationary start
}

FieldSample DisturbanceField::Sample(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) {
    throw std::invalid_argument("DisturbanceField::Sample: the position has a non-finite entry");
  }
  FieldSample s;
  const auto& walls = world_.walls();
  for (const auto& group : world_.wall_groups()) {
    PointPrismDistance nearest;
    nearest.distance_m = std::numeric_limits<double>::infinity();
    for (int index : group) {
      if (world_.wall_bounds()[index].DistanceToPoint(p) >= nearest.distance_m) continue;
      const PointPrismDistance d = DistancePointToPrism(p, walls[index].prism);
      if (d.distance_m < nearest.distance_m) nearest = d;
    }
    const double influence = std::exp(-nearest.distance_m / config_.wall_decay_length_m);
    s.confinement += influence;
    s.mean_accel_mps2 += config_.wall_mean_accel_mps2 * influence * nearest.outward_direction;
  }
  s.turbulence_std_mps2 =
      config_.calm_turbulence_std_mps2 + s.confinement * config_.wall_turbulence_std_mps2;
  return s;
}

Eigen::Vector3d DisturbanceField::AccelerationMps2(const Eigen::Vector3d& p) const {
  const FieldSample s = Sample(p);
  return s.mean_accel_mps2 + s.turbulence_std_mps2.cwiseProduct(eta_);
}

void DisturbanceField::AdvanceTurbulence(double h_s) {
  if (!std::isfinite(h_s) || h_s <= 0.0) {
    throw std::invalid_argument(
        "DisturbanceField::AdvanceTurbulence: h_s must be finite and > 0, got " +
        std::to_string(h_s));
  }
  const double rho = std::exp(-h_s / config_.turbulence_correlation_time_s);
  const double innovation = std::sqrt(1.0 - rho * rho);
  for (int i = 0; i < 3; ++i) eta_(i) = rho * eta_(i) + innovation * gaussian_.Next();
}

double DisturbanceField::GroundEffectThrustFactor(double height_m) const {
  if (!std::isfinite(height_m)) {
    throw std::invalid_argument(
        "DisturbanceField::GroundEffectThrustFactor: height_m must be finite");
  }
  if (!config_.ground_effect) return 1.0;
  const double h = std::max(height_m, config_.rotor_radius_m);
  const double ratio = config_.rotor_radius_m / (4.0 * h);
  return 1.0 / (1.0 - ratio * ratio);
}

}  // namespace skyshield::sim
