#include "dynamics/crazyflie_thrust_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::dynamics {
namespace {

// Förster (2015) coefficients, F = a pwm² + b pwm + c.
constexpr double kA = 2.130295e-11;
constexpr double kB = 1.032633e-6;
constexpr double kC = 5.484560e-4;

double Polynomial(double pwm) { return (kA * pwm + kB) * pwm + kC; }

}  // namespace

double CrazyflieMotorThrustN(double pwm) {
  if (!std::isfinite(pwm) || pwm < 0.0 || pwm > kCrazyflieThrustCommandFull) {
    throw std::invalid_argument("CrazyflieMotorThrustN: pwm must be in [0, 65535], got " +
                                std::to_string(pwm));
  }
  return Polynomial(pwm);
}

double CrazyflieMotorCommandForThrust(double thrust_n) {
  const double f_min = Polynomial(0.0);
  const double f_max = Polynomial(kCrazyflieThrustCommandFull);
  if (!std::isfinite(thrust_n) || thrust_n < f_min || thrust_n > f_max) {
    throw std::invalid_argument("CrazyflieMotorCommandForThrust: thrust_n must be in [" +
                                std::to_string(f_min) + ", " + std::to_string(f_max) + "] N, got " +
                                std::to_string(thrust_n));
  }
  // a pwm² + b pwm + (c − F) = 0, positive root written as 2(F − c) / (b + √(b² + 4a(F − c)))
  // to avoid cancellation near F = c.
  const double excess_n = thrust_n - kC;
  const double pwm = 2.0 * excess_n / (kB + std::sqrt(kB * kB + 4.0 * kA * excess_n));
  return std::fmin(std::fmax(pwm, 0.0), kCrazyflieThrustCommandFull);
}

}  // namespace skyshield::dynamics
