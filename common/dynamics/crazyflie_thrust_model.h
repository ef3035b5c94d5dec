#pragma once

// Crazyflie 2.x motor thrust map (DESIGN §8): static thrust of one motor with its propeller as a
// function of the 16-bit motor command, the PWM-to-thrust fit that Förster (2015), "System
// Identification of the Crazyflie 2.0 Nano Quadrocopter", ETH Zürich bachelor thesis, identified
// on a load cell:
//   F(pwm) = 2.130295e-11 pwm² + 1.032633e-6 pwm + 5.484560e-4   [N],  pwm ∈ [0, 65535].

namespace skyshield::dynamics {

/// Number of motors of the Crazyflie (the collective thrust f_T is their sum).
inline constexpr int kCrazyflieMotorCount = 4;

/// Largest command of the 16-bit thrust field.
inline constexpr double kCrazyflieThrustCommandFull = 65535.0;

/// The thrust command the RPYT setpoint path clamps to (cflib / firmware commander, DESIGN §8):
/// the highest collective thrust that a setpoint can actually ask for.
inline constexpr double kCrazyflieThrustCommandClamp = 60000.0;

/// Förster (2015): thrust of one motor.
/// @param pwm motor command, in [0, 65535].
/// @return thrust in N (≈ 5.5e-4 N at pwm = 0, ≈ 0.1597 N at 65535).
/// @throws std::invalid_argument if pwm is non-finite or outside [0, 65535].
double CrazyflieMotorThrustN(double pwm);

/// Inverse of CrazyflieMotorThrustN on [0, 65535] (the positive root of the quadratic).
/// @param thrust_n thrust of one motor in N, within [F(0), F(65535)].
/// @return the motor command in [0, 65535].
/// @throws std::invalid_argument if thrust_n is non-finite or outside [F(0), F(65535)].
double CrazyflieMotorCommandForThrust(double thrust_n);

}  // namespace skyshield::dynamics
