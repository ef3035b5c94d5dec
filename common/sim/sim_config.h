#pragma once

#include <Eigen/Core>

#include "dynamics/quadrotor_params.h"
#include "estimation/state_estimator.h"
#include "sim/disturbance_field.h"
#include "sim/world.h"

// Configuration of the simulated drone (DESIGN §6, the mock gateway's drone).

namespace skyshield::sim {

/// What the simulation adds to the model of paper eq. (15). Defaults: the canyon scenario's values,
/// explained in README "Simulated world".
struct DroneSimConfig {
  /// τ of the onboard attitude loop modelled as a first-order lag φ̇ = (φ_c − φ)/τ (same for θ), s
  /// (> 0). 0.05 s is a 10–90 % rise time of 0.11 s.
  double attitude_time_constant_s = 0.05;
  /// RK4 substeps per control period (the integration rate must be >= 500 Hz).
  int substeps_per_period = 10;
  /// Motion capture: one position sample every mocap_period_substeps substeps (must divide
  /// substeps_per_period, so that a sample falls on each control step); 2 gives 250 Hz.
  int mocap_period_substeps = 2;
  /// Standard deviation of the motion-capture position noise per axis, m (>= 0): sub-millimetre.
  double mocap_noise_std_m = 3e-4;
  /// Standard deviation of the attitude sensor's roll and pitch noise, rad (>= 0): the onboard attitude
  /// estimate, sampled with the motion capture.
  double attitude_noise_std_rad = 1e-3;
  /// A floor contact faster than this (downwards) is a crash, m/s (> 0).
  double max_touchdown_speed_mps = 0.5;
  /// Half extents of the drone's axis-aligned footprint box, m (> 0): the Crazyflie's 92 mm
  /// motor-to-motor frame with propellers, ≈ 0.1 m across, and its height.
  Eigen::Vector3d footprint_half_extents_m = Eigen::Vector3d(0.05, 0.05, 0.03);
};

struct SimConfig {
  dynamics::QuadrotorParams quadrotor;
  /// The control period (one Step), s; the paper's 50 Hz.
  double control_period_s = 0.02;
  DroneSimConfig drone;
  /// The gateway's state estimator (its sample_period_s is overridden by the motion capture's period).
  estimation::StateEstimatorConfig estimator;
  DisturbanceFieldConfig field;
  World world{0.0, {}};

  /// The integration step control_period_s / substeps_per_period.
  double SubstepS() const { return control_period_s / drone.substeps_per_period; }

  /// @throws std::invalid_argument if quadrotor or field is invalid.
  /// @throws std::invalid_argument if control_period_s is not finite and > 0.
  /// @throws std::invalid_argument if substeps_per_period < 1 or the substep is longer than 1/500
  /// s.
  /// @throws std::invalid_argument if mocap_period_substeps < 1 or does not divide
  /// substeps_per_period.
  /// @throws std::invalid_argument if attitude_time_constant_s or max_touchdown_speed_mps is not finite
  ///         and > 0, or mocap_noise_std_m or attitude_noise_std_rad is negative or non-finite.
  /// @throws std::invalid_argument if estimator is invalid (StateEstimatorConfig::Validate).
  /// @throws std::invalid_argument if footprint_half_extents_m is not finite and > 0.
  void Validate() const;
};

}  // namespace skyshield::sim
