#pragma once

#include <optional>

#include <Eigen/Core>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"
#include "estimation/alpha_beta_filter.h"
#include "estimation/linear_kalman_filter.h"

// The gateway's state estimate (DESIGN §3, §6): what becomes the `state` topic, from the motion-capture position
// samples, the measured attitude and the input the gateway applied.

namespace skyshield::estimation {

enum class EstimatorKind {
  /// One Kalman filter per axis over [p, v, attitude, air push] (x, y) and [p, v, air push] (z), driven by the
  /// applied input; every position and attitude sample is used (the default).
  kKalman,
  /// The constant-gain α-β tracker of velocity from positions alone; the position is the last raw sample. The
  /// estimate this project used before the Kalman filter, kept for comparison.
  kAlphaBeta,
};

/// "kalman" / "alpha_beta".
const char* EstimatorKindName(EstimatorKind kind);

/// What the estimator assumes (scenario block `state_estimator`, documented in README "State estimate").
struct StateEstimatorConfig {
  EstimatorKind kind = EstimatorKind::kKalman;
  /// T_s: the time between two position samples, s (> 0); the simulator's motion capture runs at 250 Hz.
  double sample_period_s = 0.004;
  /// σ_n: standard deviation of a position sample per axis, m (>= 0; floored at 0.1 mm in the filters, so that
  /// a noise-free setup keeps a well-conditioned gain).
  double position_noise_std_m = 3e-4;
  /// σ_att of a roll or pitch sample, rad (>= 0, floored at 1e-4 rad).
  double attitude_noise_std_rad = 1e-3;
  /// σ_a: white acceleration noise on [p, v] per axis, m/s² (> 0). The α-β tracker's only parameter (its tracking
  /// index, Kalata 1984); for the Kalman filter what the air state does not explain.
  double white_accel_std_mps2 = 0.3;
  /// τ of the onboard attitude loop as a first-order lag, s (> 0; DESIGN §6).
  double attitude_time_constant_s = 0.05;
  /// σ_θ: attitude process noise per sample period, rad (>= 0): what the lag model misses.
  double attitude_process_std_rad = 5e-4;
  /// σ_air, τ_a: the air's push as a Gauss–Markov process of this stationary standard deviation per axis (x, y,
  /// z), m/s² (> 0), and correlation time, s (> 0).
  Eigen::Vector3d air_accel_std_mps2 = Eigen::Vector3d(0.35, 0.35, 0.15);
  double air_correlation_time_s = 0.2;

  /// @throws std::invalid_argument naming the field on a value outside the ranges above.
  void Validate() const;
};

/// The estimate after the last sample.
struct StateEstimate {
  /// [p̂; v̂], m and m/s.
  dynamics::State state = dynamics::State::Zero();
  /// Roll and pitch, rad.
  Eigen::Vector2d attitude_rad = Eigen::Vector2d::Zero();
  /// Standard deviation of the position estimate's error per axis, m: √P_pp of each axis' filter (the α-β
  /// estimate's position is the raw sample: σ_n).
  Eigen::Vector3d position_std_m = Eigen::Vector3d::Zero();
};

/// Per axis (the hover linearization decouples them exactly, DESIGN §3), at each sample k, T_s after the last:
///   predict over T_s with the applied input held (x: pitch command, ∂v̇x/∂θ = g; y: roll command, ∂v̇y/∂φ = −g;
///   z: thrust deviation δf_T / m), then update with the position sample and, when given, the attitude sample.
/// Models: AttitudeLagAirAxis (x, y) and ThrustAirAxis (z) of axis_models.h (Kalman filter, Bar-Shalom, Li &
/// Kirubarajan 2001, §5.2), or the α-β tracker (AlphaBetaFilter) for EstimatorKind::kAlphaBeta.
class StateEstimator {
 public:
  /// @throws std::invalid_argument if config or quadrotor is invalid.
  StateEstimator(const StateEstimatorConfig& config, const dynamics::QuadrotorParams& quadrotor);

  /// Starts at rest at position_m with the given roll and pitch, with each filter's steady-state covariance
  /// (the fixed point of its Riccati recursion with both sensors).
  /// @throws std::invalid_argument on a non-finite entry.
  void Reset(const Eigen::Vector3d& position_m, const Eigen::Vector2d& attitude_rad);

  /// One sample period: `applied` ([f_T, φ_c, θ_c], the input the drone was given over it), then the samples.
  /// @throws std::invalid_argument on a non-finite entry (the estimate is left unchanged).
  void Step(const dynamics::Input& applied, const Eigen::Vector3d& position_m,
            const std::optional<Eigen::Vector2d>& attitude_rad);

  const StateEstimate& estimate() const { return estimate_; }
  const StateEstimatorConfig& config() const { return config_; }

 private:
  void Publish();

  StateEstimatorConfig config_;
  dynamics::QuadrotorParams quadrotor_;
  AlphaBetaFilter alpha_beta_;
  LinearKalmanFilter x_filter_, y_filter_, z_filter_;
  Eigen::MatrixXd attitude_H_, attitude_R_;
  Eigen::MatrixXd x_steady_P_, y_steady_P_, z_steady_P_;
  Eigen::Vector3d last_position_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d last_attitude_rad_ = Eigen::Vector2d::Zero();
  StateEstimate estimate_;
};

}  // namespace skyshield::estimation
