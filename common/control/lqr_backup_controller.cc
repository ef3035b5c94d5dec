#include "control/lqr_backup_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "control/linear_quadratic_regulator.h"
#include "control/matrix_checks.h"
#include "dynamics/prediction_model.h"

namespace skyshield::control {
namespace {

void RequireStates(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& goal,
                   Eigen::Index n, const char* caller) {
  if (x.size() != n || goal.size() != n) {
    throw std::invalid_argument(std::string("LqrBackupController::") + caller + ": state and goal must have " +
                                std::to_string(n) + " entries, got " + std::to_string(x.size()) + " and " +
                                std::to_string(goal.size()));
  }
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
// Written as a sum of columns so that no temporary is allocated for the dynamic-size product.
Eigen::Vector3d RawDeviation(const Eigen::MatrixXd& K, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& goal, const char* caller) {
  RequireStates(x, goal, K.cols(), caller);
  Eigen::Vector3d delta_u = Eigen::Vector3d::Zero();
  for (Eigen::Index j = 0; j < K.cols(); ++j) delta_u -= K.col(j) * (x(j) - goal(j));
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
  const Eigen::Index n = model.A_d.rows();
  if (n != dynamics::kStateSize && n != dynamics::kLagStateSize) {
    throw std::invalid_argument("LqrBackupController: model.A_d must be 6 x 6 (paper) or 8 x 8 (attitude lag), got " +
                                std::to_string(model.A_d.rows()) + " x " + std::to_string(model.A_d.cols()));
  }
  RequireShape(model.A_d, n, n, "LqrBackupController: model.A_d");
  RequireShape(model.B_d, n, dynamics::kInputSize, "LqrBackupController: model.B_d");
  RequireFinite(model.A_d, "LqrBackupController: model.A_d");
  RequireFinite(model.B_d, "LqrBackupController: model.B_d");
  params_.Validate();
  weights.Validate();

  // The paper state's weights; none on the attitude states of the lag model (DESIGN §3): the attitude is the means
  // of moving, not an objective, and the input weight already limits the tilt. (Measured with Q_θθ = 1/max_tilt²,
  // Bryson's rule with the whole tilt range: tracking RMS 3.0 cm against 2.6 cm with 0 on the seed-1 canyon LQR
  // flight, and one collision in the ten envelope-calibration flights; README "The attitude-lag model".)
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  q.head<6>() = weights.q_diag;
  const Eigen::MatrixXd Q = q.asDiagonal();
  const Eigen::MatrixXd R = weights.r_diag.asDiagonal();
  LqrResult lqr = DiscreteTimeLinearQuadraticRegulator(model.A_d, model.B_d, Q, R);
  K_ = std::move(lqr.K);
  S_ = std::move(lqr.S);
  hover_ = params_.HoverInput();
  input_lower_ = params_.InputLower();
  input_upper_ = params_.InputUpper();
  delta_lower_ = params_.DeviationInputLower();
  delta_upper_ = params_.DeviationInputUpper();
}

Eigen::Vector3d LqrBackupController::UnclippedDeviationInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                             const Eigen::Ref<const Eigen::VectorXd>& goal) const {
  return RawDeviation(K_, x, goal, "UnclippedDeviationInput");
}

Eigen::Vector3d LqrBackupController::DeviationInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                    const Eigen::Ref<const Eigen::VectorXd>& goal) const {
  const Eigen::Vector3d delta_u = RawDeviation(K_, x, goal, "DeviationInput");
  return delta_u.cwiseMax(delta_lower_).cwiseMin(delta_upper_);
}

dynamics::Input LqrBackupController::Command(const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& goal) const {
  const Eigen::Vector3d delta_u = RawDeviation(K_, x, goal, "Command");
  // u_hover + clip(δu) could leave U by one rounding; clip the absolute input into U instead
  // (the same point up to that rounding).
  return (hover_ + delta_u).cwiseMax(input_lower_).cwiseMin(input_upper_);
}

}  // namespace skyshield::control
