#include "dynamics/prediction_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::dynamics {

const char* PlantModelKindName(PlantModelKind kind) {
  switch (kind) {
    case PlantModelKind::kPaperHover:
      return "paper_hover";
    case PlantModelKind::kAttitudeLag:
      return "attitude_lag";
  }
  return "unknown";
}

void PredictionModelConfig::Validate() const {
  if (kind != PlantModelKind::kPaperHover && kind != PlantModelKind::kAttitudeLag) {
    throw std::invalid_argument("prediction_model.kind: not a model kind");
  }
  if (kind == PlantModelKind::kPaperHover) return;
  if (!std::isfinite(attitude_time_constant_s) || attitude_time_constant_s <= 0.0 || attitude_time_constant_s > 1.0) {
    throw std::invalid_argument("prediction_model.attitude_time_constant_s must be in (0, 1] s, got " +
                                std::to_string(attitude_time_constant_s));
  }
  if (!std::isfinite(attitude_disturbance_rad) || attitude_disturbance_rad < 0.0 || attitude_disturbance_rad > 0.1) {
    throw std::invalid_argument("prediction_model.attitude_disturbance_rad must be in [0, 0.1] rad, got " +
                                std::to_string(attitude_disturbance_rad));
  }
}

ContinuousLinearModel LinearizeAtHoverWithAttitudeLag(const QuadrotorParams& p, double attitude_time_constant_s) {
  if (!std::isfinite(attitude_time_constant_s) || attitude_time_constant_s <= 0.0) {
    throw std::invalid_argument("LinearizeAtHoverWithAttitudeLag: the time constant must be finite and > 0");
  }
  const ContinuousLinearModel paper = LinearizeAtHover(p);
  const double rate = 1.0 / attitude_time_constant_s;
  ContinuousLinearModel m;
  m.A = Eigen::MatrixXd::Zero(kLagStateSize, kLagStateSize);
  m.A.topLeftCorner<6, 6>() = paper.A;
  m.A(3, kLagPitchStateIndex) = paper.B(3, kPitchIndex);  // v̇_x = g θ (the attitude reached, not the command)
  m.A(4, kLagRollStateIndex) = paper.B(4, kRollIndex);    // v̇_y = −g φ
  m.A(kLagPitchStateIndex, kLagPitchStateIndex) = -rate;
  m.A(kLagRollStateIndex, kLagRollStateIndex) = -rate;
  m.B = Eigen::MatrixXd::Zero(kLagStateSize, kInputSize);
  m.B(5, kThrustIndex) = paper.B(5, kThrustIndex);  // thrust acts at once
  m.B(kLagPitchStateIndex, kPitchIndex) = rate;
  m.B(kLagRollStateIndex, kRollIndex) = rate;
  return m;
}

PredictionModel::PredictionModel(const PredictionModelConfig& config, const QuadrotorParams& params, double dt_s)
    : config_(config), params_(params) {
  config_.Validate();
  params_.Validate();
  discrete_ = config_.kind == PlantModelKind::kAttitudeLag
                  ? DiscretizeZeroOrderHold(LinearizeAtHoverWithAttitudeLag(params_, config_.attitude_time_constant_s), dt_s)
                  : DiscretizeZeroOrderHold(LinearizeAtHover(params_), dt_s);
}

Eigen::VectorXd PredictionModel::StateOf(const State& x, const Eigen::Vector3d& attitude_rad) const {
  Eigen::VectorXd out(state_dim());
  WriteStateOf(x, attitude_rad, &out);
  return out;
}

void PredictionModel::WriteStateOf(const State& x, const Eigen::Vector3d& attitude_rad, Eigen::VectorXd* out) const {
  if (out->size() != state_dim()) out->resize(state_dim());
  out->head<6>() = x;
  if (config_.kind == PlantModelKind::kAttitudeLag) {
    (*out)(kLagPitchStateIndex) = attitude_rad(1);
    (*out)(kLagRollStateIndex) = attitude_rad(0);
  }
}

Eigen::VectorXd PredictionModel::GoalOf(const State& goal) const { return StateOf(goal, Eigen::Vector3d::Zero()); }

Eigen::VectorXd PredictionModel::Disturbance(const Eigen::Ref<const Eigen::VectorXd>& x_t, const Eigen::Vector3d& delta_u_t,
                                             const Eigen::Ref<const Eigen::VectorXd>& x_next) const {
  const int n = state_dim();
  if (x_t.size() != n || x_next.size() != n) {
    throw std::invalid_argument("PredictionModel::Disturbance: states must have " + std::to_string(n) + " entries, got " +
                                std::to_string(x_t.size()) + " and " + std::to_string(x_next.size()));
  }
  if (!x_t.allFinite() || !x_next.allFinite() || !delta_u_t.allFinite()) {
    throw std::invalid_argument("PredictionModel::Disturbance: non-finite state or input");
  }
  return x_next - (discrete_.A_d * x_t + discrete_.B_d * delta_u_t);
}

Eigen::VectorXd PredictionModel::TargetHalfWidths(const Eigen::Ref<const Eigen::VectorXd>& paper_half_widths) const {
  if (paper_half_widths.size() != kStateSize) {
    throw std::invalid_argument("PredictionModel::TargetHalfWidths: want 6 paper half-widths, got " +
                                std::to_string(paper_half_widths.size()));
  }
  Eigen::VectorXd out = Eigen::VectorXd::Constant(state_dim(), 2.0 * params_.max_tilt_rad);
  out.head<6>() = paper_half_widths;
  return out;
}

void PredictionModel::ExtendDisturbanceBox(const Eigen::Ref<const Eigen::VectorXd>& lower6,
                                           const Eigen::Ref<const Eigen::VectorXd>& upper6, Eigen::VectorXd* lower,
                                           Eigen::VectorXd* upper) const {
  const int n = state_dim();
  if (lower->size() != n) lower->resize(n);
  if (upper->size() != n) upper->resize(n);
  lower->head<6>() = lower6.head<6>();
  upper->head<6>() = upper6.head<6>();
  for (int i = 6; i < n; ++i) {
    (*lower)(i) = -config_.attitude_disturbance_rad;
    (*upper)(i) = config_.attitude_disturbance_rad;
  }
}

}  // namespace skyshield::dynamics
