#include "dynamics/nonlinear_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::dynamics {

State NonlinearDerivative(const QuadrotorParams& p, const State& x, const Input& u,
                          double yaw_rad) {
  p.Validate();
  if (!x.allFinite()) {
    throw std::invalid_argument("NonlinearDerivative: state x has a non-finite entry");
  }
  if (!u.allFinite()) {
    throw std::invalid_argument("NonlinearDerivative: input u has a non-finite entry");
  }
  if (!std::isfinite(yaw_rad)) {
    throw std::invalid_argument("NonlinearDerivative: yaw_rad must be finite, got " +
                                std::to_string(yaw_rad));
  }
  const double thrust_n = u(kThrustIndex);
  const double phi = u(kRollIndex);
  const double theta = u(kPitchIndex);
  const double psi = yaw_rad;
  const double f_over_m = thrust_n / p.mass_kg;
  const double c_phi = std::cos(phi), s_phi = std::sin(phi);
  const double c_theta = std::cos(theta), s_theta = std::sin(theta);
  const double c_psi = std::cos(psi), s_psi = std::sin(psi);

  State x_dot;
  // ṗ = v
  x_dot.head<3>() = x.tail<3>();
  // v̇ = (f_T/m) R_z(ψ) R_y(θ) R_x(φ) e₃ − g e₃
  x_dot(3) = f_over_m * (c_phi * s_theta * c_psi + s_phi * s_psi);
  x_dot(4) = f_over_m * (c_phi * s_theta * s_psi - s_phi * c_psi);
  x_dot(5) = f_over_m * c_phi * c_theta - p.gravity_mps2;
  return x_dot;
}

}  // namespace skyshield::dynamics
