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

/// AttitudeLagAxis with the air's push as a fourth state: state [p, v, θ, a], input θ_c,
///   ṗ = v,  v̇ = a_θ θ + a,  θ̇ = (θ_c − θ) / τ,  ȧ = −a / τ_a + white noise,
/// the air's acceleration a a first-order Gauss–Markov (Ornstein–Uhlenbeck) process of correlation time τ_a and
/// stationary standard deviation σ_air (the simulator's turbulence has this form, DESIGN §6). F and B are the exact
/// zero-order-hold discretization; Q holds the exact per-step variance of a, σ_air² (1 − e^{−2T/τ_a}), on a alone
/// (its integrated effect on p and v within the step is left to the white acceleration σ_a), σ_θ² on θ, and
/// the white acceleration σ_a on [p, v] as in WhiteNoiseAccelerationAxis.
/// @throws std::invalid_argument as AttitudeLagAxis, and unless air_correlation_time_s and air_accel_std_mps2
///         are finite and > 0.
LinearGaussianModel AttitudeLagAirAxis(double period_s, double time_constant_s, double accel_per_attitude_mps2,
                                       double air_correlation_time_s, double air_accel_std_mps2, double accel_std_mps2,
                                       double attitude_std_rad, double measurement_std_m);

/// The vertical axis with the air's push as a Gauss–Markov state: state [p, v, a], input the thrust deviation
/// δf_T = f_T − m g (N) of the hover linearization,
///   ṗ = v,  v̇ = δf_T / m + a,  ȧ = −a / τ_a + white noise,
/// discretized exactly (zero-order hold); Q as in AttitudeLagAirAxis (white acceleration σ_a on [p, v], the exact
/// OU step variance σ_air² (1 − e^{−2T/τ_a}) on a); H = [1 0 0], R = σ_n². The ground effect's extra thrust and the
/// tilt's loss of lift are pushes the air state absorbs.
/// @throws std::invalid_argument unless every argument is finite and > 0.
LinearGaussianModel ThrustAirAxis(double period_s, double mass_kg, double air_correlation_time_s,
                                  double air_accel_std_mps2, double accel_std_mps2, double measurement_std_m);

}  // namespace skyshield::estimation
