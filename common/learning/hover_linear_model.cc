#include "learning/hover_linear_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::learning {

HoverLinearModel MakeHoverLinearModel(double dt_s, double mass_kg, double gravity_mps2) {
  for (double v : {dt_s, mass_kg, gravity_mps2}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "MakeHoverLinearModel: dt_s, mass_kg and gravity_mps2 must be finite and > 0, got " +
          std::to_string(dt_s) + ", " + std::to_string(mass_kg) + ", " +
          std::to_string(gravity_mps2));
    }
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A.topRightCorner(3, 3).setIdentity();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 3);
  B(3, 2) = gravity_mps2;   // vx ← pitch
  B(4, 1) = -gravity_mps2;  // vy ← roll
  B(5, 0) = 1.0 / mass_kg;  // vz ← thrust
  HoverLinearModel m;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(6, 6);
  m.A_d = I + A * dt_s;
  m.B_d = (I * dt_s + A * (dt_s * dt_s / 2.0)) * B;
  m.u_hover = Input(mass_kg * gravity_mps2, 0.0, 0.0);
  return m;
}

}  // namespace skyshield::learning
