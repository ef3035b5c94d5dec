#pragma once

// The Crazyflie's thrust map between the 16-bit RPYT thrust command and the collective thrust in newtons
// (DESIGN §8), for the code that speaks CRTP: the host turning f_T into a setpoint and the simulated copter
// turning a setpoint back into f_T.
//
// Model: every motor receives the same command pwm (no attitude torques) and gives the static thrust that
// Förster (2015), "System Identification of the Crazyflie 2.0 Nano Quadrocopter", ETH Zürich bachelor thesis,
// fitted on a load cell,
//   F(pwm) = a·pwm² + b·pwm + c   [N per motor],
// so the collective thrust is f_T = n·F(pwm) for n motors. The defaults are the coefficients of
// dynamics/crazyflie_thrust_model.h (the same fit; this one is configurable and works on the setpoint's
// command scale, rounding and clamping as the firmware's RPYT path does).
//
// Firmware facts (crtp_commander_rpyt.c, see commander_packets.h): a command below MIN_THRUST = 1000 sends 0 to
// the motors and a command above MAX_THRUST = 60000 is clipped. A stopped motor gives no thrust, so command 0
// maps to 0 N here (the fit's c is the extrapolation of running motors to pwm = 0, not a stopped motor).

#include <cstdint>

namespace skyshield::crtp {

/// F(pwm) = a·pwm² + b·pwm + c newtons per motor, motor_count motors.
struct ThrustModelConfig {
  double a = 2.130295e-11;  ///< N per command²
  double b = 1.032633e-6;   ///< N per command
  double c = 5.484560e-4;   ///< N
  int motor_count = 4;

  /// @throws std::invalid_argument if a coefficient is non-finite, a < 0, b < 0, c < 0, a = b = 0 (no
  ///         dependence on the command) or motor_count < 1.
  void Validate() const;
};

class ThrustModel {
 public:
  /// @throws std::invalid_argument if config is invalid (ThrustModelConfig::Validate).
  explicit ThrustModel(const ThrustModelConfig& config = ThrustModelConfig{});

  const ThrustModelConfig& config() const { return config_; }

  /// The collective thrust n·F(command) in N for a command the motors receive. Command 0 is 0 N (motors
  /// off); commands above 60000 are taken as 60000 (the firmware clips them). Commands 1..999 are evaluated
  /// as given: the caller that mirrors the firmware maps them to 0 first (the firmware does).
  double ThrustNewtonsFromCommand(uint16_t command) const;

  /// The command whose collective thrust is nearest to total_n: the positive root of
  /// a·pwm² + b·pwm + (c − total_n/n) = 0, rounded to the nearest integer and clamped to [0, 60000].
  /// total_n <= 0 gives 0 (motors off). A positive thrust below n·F(1) (the smallest thrust a running motor
  /// gives) maps to 1, the smallest non-zero command, so that "some thrust" is never silently "off"; the
  /// firmware itself turns commands below 1000 into 0, which the caller decides about.
  /// @throws std::invalid_argument if total_n is non-finite.
  uint16_t CommandFromThrustNewtons(double total_n) const;

  /// n·F(60000): the largest collective thrust a setpoint can ask for, N.
  double MaxThrustNewtons() const;

 private:
  double MotorThrustNewtons(double pwm) const;

  ThrustModelConfig config_;
};

}  // namespace skyshield::crtp
