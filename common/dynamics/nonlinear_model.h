#pragma once

#include "dynamics/quadrotor_params.h"

// Paper eq. (15): the translational dynamics of the quadrotor under an onboard attitude loop,
// ẋ = f(x, u) (+ w), with the attitude (φ, θ, ψ) taken as set instantly.
//
// The thrust acts along the body z axis, so the acceleration is (f_T / m) R e₃ − g e₃ with the
// standard Z-Y-X (yaw-pitch-roll) rotation R = R_z(ψ) R_y(θ) R_x(φ):
//   ṗ   = v
//   v̇_x = (f_T/m) (cos φ sin θ cos ψ + sin φ sin ψ)
//   v̇_y = (f_T/m) (cos φ sin θ sin ψ − sin φ cos ψ)
//   v̇_z = (f_T/m) cos φ cos θ − g
// The printed eq. (15) leaves f_T/m outside a parenthesis in the v_x and v_y rows and has
// "+ sin φ cos ψ" in the v_y row; both are typos: only the form above is a rotation, and only it
// linearizes to the paper's own B matrix (∂v̇_y/∂φ = −g at hover, §IV-A).

namespace skyshield::dynamics {

/// Paper eq. (15) without the disturbance term: f(x, u) for the Z-Y-X attitude convention.
/// @param p physical parameters (only mass_kg and gravity_mps2 enter; the input box U is not
///          applied: saturation is the caller's choice).
/// @param x state [x y z vx vy vz] (m, m/s), world frame, z up.
/// @param u input [f_T (N), φ (rad), θ (rad)].
/// @param yaw_rad yaw ψ in rad (0: body x along world x, as for the linearization).
/// @return ẋ = [vx vy vz ax ay az] in m/s and m/s².
/// @throws std::invalid_argument if p is invalid (QuadrotorParams::Validate).
/// @throws std::invalid_argument if x, u or yaw_rad has a non-finite entry.
State NonlinearDerivative(const QuadrotorParams& p, const State& x, const Input& u,
                          double yaw_rad = 0.0);

}  // namespace skyshield::dynamics
