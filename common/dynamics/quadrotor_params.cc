#include "dynamics/quadrotor_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::dynamics {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

void RequireFinite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("QuadrotorParams: ") + name + " must be finite, got " +
                                std::to_string(value));
  }
}

}  // namespace

void QuadrotorParams::Validate() const {
  RequireFinite(mass_kg, "mass_kg");
  RequireFinite(gravity_mps2, "gravity_mps2");
  RequireFinite(thrust_min_n, "thrust_min_n");
  RequireFinite(thrust_max_n, "thrust_max_n");
  RequireFinite(max_tilt_rad, "max_tilt_rad");
  if (mass_kg <= 0.0) {
    throw std::invalid_argument("QuadrotorParams: mass_kg must be > 0, got " +
                                std::to_string(mass_kg));
  }
  if (gravity_mps2 <= 0.0) {
    throw std::invalid_argument("QuadrotorParams: gravity_mps2 must be > 0, got " +
                                std::to_string(gravity_mps2));
  }
  if (thrust_min_n < 0.0) {
    throw std::invalid_argument("QuadrotorParams: thrust_min_n must be >= 0, got " +
                                std::to_string(thrust_min_n));
  }
  const double hover_n = HoverThrustN();
  if (thrust_max_n <= hover_n) {
    throw std::invalid_argument(
        "QuadrotorParams: thrust_max_n must exceed the hover thrust m g = " +
        std::to_string(hover_n) + " N, got " + std::to_string(thrust_max_n));
  }
  if (thrust_min_n >= hover_n) {
    throw std::invalid_argument(
        "QuadrotorParams: thrust_min_n must be below the hover thrust m g = " +
        std::to_string(hover_n) + " N, got " + std::to_string(thrust_min_n));
  }
  if (max_tilt_rad <= 0.0 || max_tilt_rad >= kHalfPi) {
    throw std::invalid_argument("QuadrotorParams: max_tilt_rad must be in (0, pi/2), got " +
                                std::to_string(max_tilt_rad));
  }
}

double QuadrotorParams::HoverThrustN() const { return mass_kg * gravity_mps2; }

Input QuadrotorParams::HoverInput() const { return Input(HoverThrustN(), 0.0, 0.0); }

Input QuadrotorParams::InputLower() const {
  return Input(thrust_min_n, -max_tilt_rad, -max_tilt_rad);
}

Input QuadrotorParams::InputUpper() const {
  return Input(thrust_max_n, max_tilt_rad, max_tilt_rad);
}

Eigen::Vector3d QuadrotorParams::DeviationInputLower() const { return InputLower() - HoverInput(); }

Eigen::Vector3d QuadrotorParams::DeviationInputUpper() const { return InputUpper() - HoverInput(); }

}  // namespace skyshield::dynamics
