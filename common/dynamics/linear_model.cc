#include "dynamics/linear_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "util/shape_text.h"

namespace skyshield::dynamics {
namespace {

void RequireDroneShape(const DiscreteLinearModel& m, const char* caller) {
  if (m.A_d.rows() != kStateSize || m.A_d.cols() != kStateSize) {
    throw std::invalid_argument(std::string(caller) + ": A_d must be 6 x 6, got " + util::ShapeText(m.A_d));
  }
  if (m.B_d.rows() != kStateSize || m.B_d.cols() != kInputSize) {
    throw std::invalid_argument(std::string(caller) + ": B_d must be 6 x 3, got " + util::ShapeText(m.B_d));
  }
  if (!m.A_d.allFinite() || !m.B_d.allFinite()) {
    throw std::invalid_argument(std::string(caller) + ": A_d or B_d has a non-finite entry");
  }
}

template <typename Derived>
void RequireFinite(const Eigen::MatrixBase<Derived>& v, const char* caller, const char* name) {
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string(caller) + ": " + name + " has a non-finite entry");
  }
}

}  // namespace

ContinuousLinearModel LinearizeAtHover(const QuadrotorParams& p) {
  p.Validate();
  ContinuousLinearModel m;
  m.A = Eigen::MatrixXd::Zero(kStateSize, kStateSize);
  m.A.topRightCorner<3, 3>().setIdentity();  // ṗ = v
  m.B = Eigen::MatrixXd::Zero(kStateSize, kInputSize);
  m.B(3, kPitchIndex) = p.gravity_mps2;    // ∂v̇_x/∂θ = (f/m) cos φ cos θ = g
  m.B(4, kRollIndex) = -p.gravity_mps2;    // ∂v̇_y/∂φ = −(f/m) cos φ = −g
  m.B(5, kThrustIndex) = 1.0 / p.mass_kg;  // ∂v̇_z/∂f_T = cos φ cos θ / m = 1/m
  return m;
}

DiscreteLinearModel DiscretizeZeroOrderHold(const ContinuousLinearModel& m, double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: dt_s must be finite and > 0, got " +
                                std::to_string(dt_s));
  }
  const Eigen::Index n = m.A.rows();
  const Eigen::Index k = m.B.cols();
  if (n == 0 || m.A.cols() != n) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: A must be square and non-empty, got " +
                                util::ShapeText(m.A));
  }
  if (k == 0 || m.B.rows() != n) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: B must be " + std::to_string(n) +
                                " x k with k >= 1, got " + util::ShapeText(m.B));
  }
  if (!m.A.allFinite() || !m.B.allFinite()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: A or B has a non-finite entry");
  }
  // Van Loan (1978): M = [A B; 0 0] dt,  exp(M) = [A_d B_d; 0 I].
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + k, n + k);
  M.topLeftCorner(n, n) = m.A * dt_s;
  M.topRightCorner(n, k) = m.B * dt_s;
  const Eigen::MatrixXd exp_M = M.exp();
  DiscreteLinearModel d;
  d.A_d = exp_M.topLeftCorner(n, n);
  d.B_d = exp_M.topRightCorner(n, k);
  d.dt_s = dt_s;
  if (!d.A_d.allFinite() || !d.B_d.allFinite()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: exp(A dt) overflowed for dt_s = " +
                                std::to_string(dt_s));
  }
  return d;
}

DiscreteLinearModel DiscretizeHoverModel(const QuadrotorParams& p, double dt_s) {
  return DiscretizeZeroOrderHold(LinearizeAtHover(p), dt_s);
}

State PredictLinear(const DiscreteLinearModel& m, const State& x, const Eigen::Vector3d& delta_u) {
  RequireDroneShape(m, "PredictLinear");
  RequireFinite(x, "PredictLinear", "x");
  RequireFinite(delta_u, "PredictLinear", "delta_u");
  return m.A_d * x + m.B_d * delta_u;
}

State DisturbanceFromTransition(const DiscreteLinearModel& m, const State& x_t,
                                const Eigen::Vector3d& delta_u_t, const State& x_next) {
  RequireDroneShape(m, "DisturbanceFromTransition");
  RequireFinite(x_t, "DisturbanceFromTransition", "x_t");
  RequireFinite(delta_u_t, "DisturbanceFromTransition", "delta_u_t");
  RequireFinite(x_next, "DisturbanceFromTransition", "x_next");
  // w_t = x_{t+1} − (A_d x_t + B_d δu_t)
  return x_next - (m.A_d * x_t + m.B_d * delta_u_t);
}

}  // namespace skyshield::dynamics
