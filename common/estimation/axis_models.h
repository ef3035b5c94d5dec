#pragma once

#include "estimation/linear_kalman_filter.h"

// Per-axis models of the drone for the Kalman filter (DESIGN §3, §6). The three axes decouple exactly in the
// hover linearization, so the estimator runs one small filter per axis.

namespace skyshield::estimation {

/// Position measured every `period_s`; the velocity driven by white acceleration noise: the discrete white
/// noise acceleration model (Bar-Shalom, Li & Kirubarajan 2001, §6.3.2), state [p, v], no input:
///   F = [1 T; 0 1],  Q = σ_a² [T⁴/4 T³/2; T³/2 T²],  H = [1 0],  R = σ_n².
/// Its steady-state gain is the α-β tracker's [α, β/T] (Kalata 1984, tracking index λ = σ_a T² / σ_n).
/// @throws std::invalid_argument unless period_s, accel_std_mps2 and measurement_std_m are finite and > 0.
LinearGaussianModel WhiteNoiseAccelerationAxis(double period_s, double accel_std_mps2, double measurement_std_m);

/// One tilt axis of the Crazyflie with its onboard attitude loop as a first-order lag (DESIGN §3, §6), state
/// [p, v, θ], input the commanded attitude θ_c:
///   ṗ = v,  v̇ = a_θ θ,  θ̇ = (θ_c − θ) / τ,
/// with a_θ = ∂v̇/∂θ of the hover linearization (g for x per pitch, −g for y per roll), discretized exactly
/// (zero-order hold, dynamics::DiscretizeZeroOrderHold). Process noise: white acceleration σ_a on [p, v] as in
/// WhiteNoiseAccelerationAxis, and white attitude noise σ_θ per step on θ; H = [1 0 0], R = σ_n².
/// @throws std::invalid_argument unless period_s, time_constant_s, accel_std_mps2 and measurement_std_m are
///         finite and > 0, attitude_std_rad finite and >= 0, accel_per_attitude_mps2 finite and non-zero.
LinearGaussianModel AttitudeLagAxis(double period_s, double time_constant_s, double accel_per_attitude_mps2,
                                    double accel_std_mps2, double attitude_std_rad, double measurement_std_m);

}  // namespace skyshield::estimation
