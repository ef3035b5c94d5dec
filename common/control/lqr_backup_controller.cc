#include "control/lqr_backup_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "control/linear_quadratic_regulator.h"
#include "control/matrix_checks.h"

namespace skyshield::control {
namespace {

void RequireFiniteStates(const dynamics::State& x, const dynamics::State& goal,
                         const char* caller) {
  if (!x.allFinite()) {
    throw std::invalid_argument(std::string("LqrBackupController::") + caller +
                                ": state x has a non-finite entry");
  }
  if (!goal.allFinite()) {
    throw std::invalid_argument(std::string("LqrBackupController::") + caller +
                                ": goal has a non-finite entry");
  }
}

// δu = −K (x − g); a finite but huge error could overflow (and 0 · ∞ = NaN), so reject it.
Eigen::Vector3d RawDeviation(const Eigen::Matrix<double, 3, 6>& K, const dynamics::State& x,
                             const dynamics::State& goal, const char* caller) {
  RequireFiniteStates(x, goal, caller);
  const Eigen::Vector3d delta_u = -K * (x - goal);
  if (!delta_u.allFinite()) {
    throw std::invalid_argument(std::string("LqrBackupController::") + caller +
                                ": -K (x - goal) overflowed");
  }
  return delta_u;
}

}  // namespace

LqrWeights LqrWeights::Bryson(const Eigen::Matrix<double, 6, 1>& max_state_deviation,
                              const Eigen::Vector3d& max_input_deviation) {
  for (int i = 0; i < 6; ++i) {
    const double x_max = max_state_deviation(i);
    if (!std::isfinite(x_max) || x_max <= 0.0) {
      throw std::invalid_argument("LqrWeights::Bryson: max_state_deviation(" + std::to_string(i) +
                                  ") must be finite and > 0, got " + std::to_string(x_max));
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double u_max = max_input_deviation(j);
    if (!std::isfinite(u_max) || u_max <= 0.0) {
      throw std::invalid_argument("LqrWeights::Bryson: max_input_deviation(" + std::to_string(j) +
                                  ") must be finite and > 0, got " + std::to_string(u_max));
    }
  }
  LqrWeights w;
  // Q_ii = 1 / x_i,max², R_jj = 1 / u_j,max²
  w.q_diag = max_state_deviation.cwiseAbs2().cwiseInverse();
  w.r_diag = max_input_deviation.cwiseAbs2().cwiseInverse();
  return w;
}

LqrWeights LqrWeights::Default(const dynamics::QuadrotorParams& params) {
  params.Validate();
  Eigen::Matrix<double, 6, 1> x_max;
  x_max << kDefaultMaxPositionErrorM, kDefaultMaxPositionErrorM, kDefaultMaxPositionErrorM,
      kDefaultMaxVelocityErrorMps, kDefaultMaxVelocityErrorMps, kDefaultMaxVelocityErrorMps;
  const double hover_n = params.HoverThrustN();
  const double thrust_max_deviation_n =
      std::min(params.thrust_max_n - hover_n, hover_n - params.thrust_min_n);
  const Eigen::Vector3d u_max(thrust_max_deviation_n, params.max_tilt_rad, params.max_tilt_rad);
  return Bryson(x_max, u_max);
}

void LqrWeights::Validate() const {
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(q_diag(i)) || q_diag(i) < 0.0) {
      throw std::invalid_argument("LqrWeights: q_diag(" + std::to_string(i) +
                                  ") must be finite and >= 0, got " + std::to_string(q_diag(i)));
    }
  }
  for (int j = 0; j < 3; ++j) {
    if (!std::isfinite(r_diag(j)) || r_diag(j) <= 0.0) {
      throw std::invalid_argument("LqrWeights: r_diag(" + std::to_string(j) +
                                  ") must be finite and > 0, got " + std::to_string(r_diag(j)));
    }
  }
}

LqrBackupController::LqrBackupController(const dynamics::DiscreteLinearModel& model,
                                         const dynamics::QuadrotorParams& params,
                                         const LqrWeights& weights)
    : params_(params) {
  RequireShape(model.A_d, dynamics::kStateSize, dynamics::kStateSize,
               "LqrBackupController: model.A_d");
  RequireShape(model.B_d, dynamics::kStateSize, dynamics::kInputSize,
               "LqrBackupController: model.B_d");
  RequireFinite(model.A_d, "LqrBackupController: model.A_d");
  RequireFinite(model.B_d, "LqrBackupController: model.B_d");
  params_.Validate();
  weights.Validate();

  const Eigen::MatrixXd Q = weights.q_diag.asDiagonal();
  const Eigen::MatrixXd R = weights.r_diag.asDiagonal();
  LqrResult lqr = DiscreteTimeLinearQuadraticRegulator(model.A_d, model.B_d, Q, R);
  K_ = std::move(lqr.K);
  S_ = std::move(lqr.S);
  K_fixed_ = K_;
  hover_ = params_.HoverInput();
  input_lower_ = params_.InputLower();
  input_upper_ = params_.InputUpper();
  delta_lower_ = params_.DeviationInputLower();
  delta_upper_ = params_.DeviationInputUpper();
}

Eigen::Vector3d LqrBackupController::UnclippedDeviationInput(const dynamics::State& x,
                                                             const dynamics::State& goal) const {
  return RawDeviation(K_fixed_, x, goal, "UnclippedDeviationInput");
}

Eigen::Vector3d LqrBackupController::DeviationInput(const dynamics::State& x,
                                                    const dynamics::State& goal) const {
  const Eigen::Vector3d delta_u = RawDeviation(K_fixed_, x, goal, "DeviationInput");
  return delta_u.cwiseMax(delta_lower_).cwiseMin(delta_upper_);
}

dynamics::Input LqrBackupController::Command(const dynamics::State& x,
                                             const dynamics::State& goal) const {
  const Eigen::Vector3d delta_u = RawDeviation(K_fixed_, x, goal, "Command");
  // u_hover + clip(δu) could leave U by one rounding; clip the absolute input into U instead
  // (the same point up to that rounding).
  return (hover_ + delta_u).cwiseMax(input_lower_).cwiseMin(input_upper_);
}

}  // namespace skyshield::control
