#pragma once

#include <Eigen/Core>

#include "dynamics/quadrotor_params.h"

// The linearized model of paper §IV-A, its exact zero-order-hold discretization and the per-step
// disturbance of paper §III-B.

namespace skyshield::dynamics {

/// ẋ = A x + B δu with δu = u − u_hover (n_x × n_x and n_x × n_u).
struct ContinuousLinearModel {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
};

/// Paper §IV-A: the small-angle linearization of eq. (15) at hover (x arbitrary with v = 0,
/// u_hover = [m g, 0, 0], ψ = 0), the Jacobians A = ∂f/∂x and B = ∂f/∂u:
///   A = [0 I; 0 0] (6 × 6),   B(3,2) = g (v̇_x per pitch), B(4,1) = −g (v̇_y per roll),
///   B(5,0) = 1/m (v̇_z per thrust), every other entry 0 (6 × 3).
/// A is nilpotent (A² = 0).
/// @throws std::invalid_argument if p is invalid (QuadrotorParams::Validate).
ContinuousLinearModel LinearizeAtHover(const QuadrotorParams& p);

/// x_{t+1} = A_d x_t + B_d δu_t (+ w_t) at the sample time dt_s.
struct DiscreteLinearModel {
  Eigen::MatrixXd A_d;
  Eigen::MatrixXd B_d;
  double dt_s = 0.0;
};

/// Exact zero-order-hold discretization for any A (Van Loan 1978, "Computing integrals involving
/// the matrix exponential", IEEE TAC 23(3), Thm. 1):
///   exp([A B; 0 0] dt) = [A_d B_d; 0 I],  i.e.  A_d = e^{A dt},  B_d = ∫₀^dt e^{A s} ds B,
/// evaluated with Eigen's MatrixFunctions (scaling and squaring with Padé approximants,
/// Higham 2005). For the drone (A² = 0) this is A_d = I + A dt, B_d = (I dt + A dt²/2) B.
/// @param m continuous model, A n × n (n ≥ 1), B n × k (k ≥ 1).
/// @param dt_s sample time in s, > 0.
/// @throws std::invalid_argument if dt_s is non-finite or <= 0.
/// @throws std::invalid_argument if A is empty or not square, or B is empty or has not n rows.
/// @throws std::invalid_argument if A or B has a non-finite entry.
/// @throws std::invalid_argument if e^{A dt} overflows (non-finite A_d or B_d).
DiscreteLinearModel DiscretizeZeroOrderHold(const ContinuousLinearModel& m, double dt_s);

/// LinearizeAtHover(p) discretized with DiscretizeZeroOrderHold at dt_s.
/// @throws std::invalid_argument as LinearizeAtHover and DiscretizeZeroOrderHold.
DiscreteLinearModel DiscretizeHoverModel(const QuadrotorParams& p, double dt_s);

/// One step of the undisturbed discrete model: A_d x + B_d δu.
/// @param m discrete model with A_d 6 × 6 and B_d 6 × 3.
/// @param x state (m, m/s).
/// @param delta_u deviation input u − u_hover (N, rad, rad).
/// @throws std::invalid_argument if m.A_d is not 6 × 6 or m.B_d is not 6 × 3.
/// @throws std::invalid_argument if m, x or delta_u has a non-finite entry.
State PredictLinear(const DiscreteLinearModel& m, const State& x, const Eigen::Vector3d& delta_u);

/// Paper §III-B: the additive disturbance of one step, everything the linear model misses,
///   w_t = x_{t+1} − (A_d x_t + B_d δu_t).
/// @param m discrete model with A_d 6 × 6 and B_d 6 × 3.
/// @param x_t state at step t; @param delta_u_t deviation input applied over [t, t+1);
/// @param x_next measured state at step t+1.
/// @throws std::invalid_argument if m.A_d is not 6 × 6 or m.B_d is not 6 × 3.
/// @throws std::invalid_argument if m, x_t, delta_u_t or x_next has a non-finite entry.
State DisturbanceFromTransition(const DiscreteLinearModel& m, const State& x_t,
                                const Eigen::Vector3d& delta_u_t, const State& x_next);

}  // namespace skyshield::dynamics
