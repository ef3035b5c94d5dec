#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sim/random_source.h"
#include "sim/world.h"

// The air disturbance of the canyon (paper §V: "the reflection of the thrusted air from the walls
// and the ground"; DESIGN §6): a mean push that grows as the walls close in, turbulent coloured
// noise whose intensity grows the same way, and ground effect.

namespace skyshield::sim {

/// Parameters of the field. The defaults are the canyon scenario's values; README "Simulated world"
/// explains each one.
struct DisturbanceFieldConfig {
  /// L: distance over which a wall's influence falls by e, m (> 0).
  double wall_decay_length_m = 0.15;
  /// a_w: mean acceleration per unit of a wall's influence, along the direction from the wall to
  /// the drone, m/s² (> 0 pushes away from the wall: reflected downwash; < 0 would pull towards
  /// it).
  double wall_mean_accel_mps2 = 0.5;
  /// σ₀: turbulence standard deviation in calm air, per axis x, y, z, m/s² (>= 0).
  Eigen::Vector3d calm_turbulence_std_mps2 = Eigen::Vector3d(0.1, 0.1, 0.1);
  /// σ_w: added turbulence standard deviation per unit of confinement, per axis, m/s² (>= 0).
  Eigen::Vector3d wall_turbulence_std_mps2 = Eigen::Vector3d(0.35, 0.35, 0.15);
  /// τ_c: correlation time of the turbulence (Ornstein–Uhlenbeck), s (> 0).
  double turbulence_correlation_time_s = 0.2;
  /// Cheeseman & Bennett (1955) ground effect on the thrust.
  bool ground_effect = true;
  /// Rotor radius R for the ground effect, m (> 0); the Crazyflie's 45 mm propellers.
  double rotor_radius_m = 0.0225;

  /// @throws std::invalid_argument if a value is non-finite, L <= 0, τ_c <= 0, R <= 0, or a
  /// standard
  ///         deviation is negative.
  void Validate() const;
};

/// The deterministic part of the field at one point.
struct FieldSample {
  /// c(p) = Σ_walls exp(−d_w(p)/L), d_w the distance of p to the nearest piece of wall w.
  double confinement = 0.0;
  /// a_mean(p) = a_w Σ_walls exp(−d_w/L) n_w, n_w the unit direction from wall w's nearest point to
  /// p.
  Eigen::Vector3d mean_accel_mps2 = Eigen::Vector3d::Zero();
  /// σ(p) = σ₀ + σ_w c(p) (per axis).
  Eigen::Vector3d turbulence_std_mps2 = Eigen::Vector3d::Zero();
};

/// a(p, t) = a_mean(p) + σ(p) ⊙ η(t), with η a 3-D Ornstein–Uhlenbeck process of unit stationary
/// variance and correlation time τ_c (Uhlenbeck & Ornstein 1930), advanced exactly:
///   η(t + h) = e^{−h/τ_c} η(t) + √(1 − e^{−2h/τ_c}) ξ,  ξ ~ N(0, I),
/// started from its stationary law N(0, I). η is the same for every p at one instant (the drone
/// samples the field only where it is); the intensity σ(p) is where the drone is now.
/// Deterministic per seed.
class DisturbanceField {
 public:
  /// @throws std::invalid_argument if config is invalid (DisturbanceFieldConfig::Validate).
  DisturbanceField(const DisturbanceFieldConfig& config, World world, std::uint64_t seed);

  /// @throws std::invalid_argument if p is non-finite.
  FieldSample Sample(const Eigen::Vector3d& p) const;
  /// a(p, t) at the current η.
  /// @throws std::invalid_argument if p is non-finite.
  Eigen::Vector3d AccelerationMps2(const Eigen::Vector3d& p) const;
  /// Advances η by h_s.
  /// @throws std::invalid_argument if h_s is not finite and > 0.
  void AdvanceTurbulence(double h_s);
  /// η(t), the unit turbulence state.
  const Eigen::Vector3d& turbulence_state() const { return eta_; }

  /// Cheeseman & Bennett (1955), "The effect of the ground on a helicopter rotor in forward
  /// flight", ARC R&M 3021: T_IGE / T_OGE = 1 / (1 − (R / 4h)²) at height h of the rotor above the
  /// floor, with h clamped to >= R (the formula's pole is at h = R/4; the factor is at most 16/15).
  /// 1 when ground_effect is off.
  /// @throws std::invalid_argument if height_m is non-finite.
  double GroundEffectThrustFactor(double height_m) const;

  const DisturbanceFieldConfig& config() const { return config_; }
  const World& world() const { return world_; }

 private:
  DisturbanceFieldConfig config_;
  World world_;
  GaussianSource gaussian_;
  Eigen::Vector3d eta_;
};

}  // namespace skyshield::sim
