#include "estimation/state_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimation/axis_models.h"

namespace skyshield::estimation {
namespace {

// The filters use at least these sensor noises (a noise-free sensor would give a singular innovation).
constexpr double kMinPositionNoiseStdM = 1e-4;
constexpr double kMinAttitudeNoiseStdRad = 1e-4;
// The initial standard deviation of velocity and attitude: a drone at rest, roughly.
constexpr double kInitialVelocityStdMps = 0.1;
constexpr double kInitialAttitudeStdRad = 0.01;

void RequirePositive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("state estimator: ") + what + " must be finite and > 0, got " +
                                std::to_string(v));
  }
}

void RequireNonNegative(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument(std::string("state estimator: ") + what + " must be finite and >= 0, got " +
                                std::to_string(v));
  }
}

double PositionNoise(const StateEstimatorConfig& c) {
  return std::max(c.position_noise_std_m, kMinPositionNoiseStdM);
}

AlphaBetaFilter MakeAlphaBeta(const StateEstimatorConfig& c) {
  c.Validate();
  return AlphaBetaFilter(AlphaBetaGainsFromTrackingIndex(c.white_accel_std_mps2, PositionNoise(c), c.sample_period_s),
                         c.sample_period_s);
}

LinearKalmanFilter MakeTiltAxis(const StateEstimatorConfig& c, double accel_per_attitude_mps2, double air_std) {
  return LinearKalmanFilter(AttitudeLagAirAxis(c.sample_period_s, c.attitude_time_constant_s, accel_per_attitude_mps2,
                                               c.air_correlation_time_s, air_std, c.white_accel_std_mps2,
                                               c.attitude_process_std_rad, PositionNoise(c)));
}

LinearKalmanFilter MakeVerticalAxis(const StateEstimatorConfig& c, const dynamics::QuadrotorParams& q) {
  return LinearKalmanFilter(ThrustAirAxis(c.sample_period_s, q.mass_kg, c.air_correlation_time_s,
                                          c.air_accel_std_mps2.z(), c.white_accel_std_mps2, PositionNoise(c)));
}

Eigen::VectorXd One(double v) { return Eigen::VectorXd::Constant(1, v); }

// Iterations of the covariance recursion that take P to its steady state (the filters converge within a few
// hundred samples; 2,000 is 8 s at 250 Hz).
constexpr int kSteadyStateIterations = 2000;

/// The steady-state (a priori → a posteriori) covariance of `filter`'s model with its sensors: the fixed point
/// of the Riccati recursion, found by iterating it from P0 on a copy (the state does not enter P).
Eigen::MatrixXd SteadyStateCovariance(LinearKalmanFilter filter, const Eigen::MatrixXd& P0,
                                      const Eigen::MatrixXd* extra_H, const Eigen::MatrixXd* extra_R) {
  const Eigen::Index n = filter.model().F.rows();
  filter.Reset(Eigen::VectorXd::Zero(n), P0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(filter.model().B.cols());
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(filter.model().H.rows());
  for (int i = 0; i < kSteadyStateIterations; ++i) {
    filter.Predict(u);
    filter.Update(z);
    if (extra_H) filter.Update(Eigen::VectorXd::Zero(extra_H->rows()), *extra_H, *extra_R);
  }
  return filter.covariance();
}

}  // namespace

const char* EstimatorKindName(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::kKalman:
      return "kalman";
    case EstimatorKind::kAlphaBeta:
      return "alpha_beta";
  }
  return "unknown";
}

void StateEstimatorConfig::Validate() const {
  if (kind != EstimatorKind::kKalman && kind != EstimatorKind::kAlphaBeta) {
    throw std::invalid_argument("state estimator: unknown kind " + std::to_string(static_cast<int>(kind)));
  }
  RequirePositive(sample_period_s, "sample_period_s");
  RequireNonNegative(position_noise_std_m, "position_noise_std_m");
  RequireNonNegative(attitude_noise_std_rad, "attitude_noise_std_rad");
  RequirePositive(white_accel_std_mps2, "white_accel_std_mps2");
  RequirePositive(attitude_time_constant_s, "attitude_time_constant_s");
  RequireNonNegative(attitude_process_std_rad, "attitude_process_std_rad");
  for (int i = 0; i < 3; ++i) RequirePositive(air_accel_std_mps2(i), "air_accel_std_mps2");
  RequirePositive(air_correlation_time_s, "air_correlation_time_s");
}

StateEstimator::StateEstimator(const StateEstimatorConfig& config, const dynamics::QuadrotorParams& quadrotor)
    : config_(config),
      quadrotor_(quadrotor),
      alpha_beta_(MakeAlphaBeta(config)),
      // x per pitch: ∂v̇x/∂θ = g; y per roll: ∂v̇y/∂φ = −g (hover linearization, paper eq. 15).
      x_filter_(MakeTiltAxis(config, quadrotor.gravity_mps2, config.air_accel_std_mps2.x())),
      y_filter_(MakeTiltAxis(config, -quadrotor.gravity_mps2, config.air_accel_std_mps2.y())),
      z_filter_(MakeVerticalAxis(config, quadrotor)) {
  quadrotor_.Validate();
  attitude_H_ = Eigen::RowVector4d(0.0, 0.0, 1.0, 0.0);
  const double attitude_noise = std::max(config_.attitude_noise_std_rad, kMinAttitudeNoiseStdRad);
  attitude_R_ = Eigen::MatrixXd::Constant(1, 1, attitude_noise * attitude_noise);
  Reset(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
}

void StateEstimator::Reset(const Eigen::Vector3d& position_m, const Eigen::Vector2d& attitude_rad) {
  if (!position_m.allFinite() || !attitude_rad.allFinite()) {
    throw std::invalid_argument("StateEstimator::Reset: a non-finite position or attitude");
  }
  // At rest at the samples, with the covariance the filters settle to in flight: a start from a looser prior
  // would spend its first samples converging, and that transient is what the shield would call disturbance.
  if (x_steady_P_.size() == 0) {
    const double sigma_n = PositionNoise(config_);
    const double v0 = kInitialVelocityStdMps * kInitialVelocityStdMps;
    const double th0 = kInitialAttitudeStdRad * kInitialAttitudeStdRad;
    const auto tilt_prior = [&](double air_std) {
      return Eigen::Vector4d(sigma_n * sigma_n, v0, th0, air_std * air_std).asDiagonal().toDenseMatrix();
    };
    x_steady_P_ = SteadyStateCovariance(x_filter_, tilt_prior(config_.air_accel_std_mps2.x()), &attitude_H_, &attitude_R_);
    y_steady_P_ = SteadyStateCovariance(y_filter_, tilt_prior(config_.air_accel_std_mps2.y()), &attitude_H_, &attitude_R_);
    const double az = config_.air_accel_std_mps2.z();
    z_steady_P_ = SteadyStateCovariance(
        z_filter_, Eigen::Vector3d(sigma_n * sigma_n, v0, az * az).asDiagonal().toDenseMatrix(), nullptr, nullptr);
  }
  // [p, v, θ, a] per tilt axis: θ is roll for y, pitch for x.
  x_filter_.Reset(Eigen::Vector4d(position_m.x(), 0.0, attitude_rad(1), 0.0), x_steady_P_);
  y_filter_.Reset(Eigen::Vector4d(position_m.y(), 0.0, attitude_rad(0), 0.0), y_steady_P_);
  z_filter_.Reset(Eigen::Vector3d(position_m.z(), 0.0, 0.0), z_steady_P_);
  alpha_beta_.Reset(position_m);
  last_position_m_ = position_m;
  last_attitude_rad_ = attitude_rad;
  Publish();
}

void StateEstimator::Step(const dynamics::Input& applied, const Eigen::Vector3d& position_m,
                          const std::optional<Eigen::Vector2d>& attitude_rad) {
  if (!applied.allFinite() || !position_m.allFinite() || (attitude_rad && !attitude_rad->allFinite())) {
    throw std::invalid_argument("StateEstimator::Step: a non-finite input, position or attitude sample");
  }
  last_position_m_ = position_m;
  if (attitude_rad) last_attitude_rad_ = *attitude_rad;
  if (config_.kind == EstimatorKind::kAlphaBeta) {
    alpha_beta_.Update(position_m);
    Publish();
    return;
  }
  const double roll_c = applied(dynamics::kRollIndex), pitch_c = applied(dynamics::kPitchIndex);
  const double delta_thrust_n = applied(dynamics::kThrustIndex) - quadrotor_.HoverInput()(dynamics::kThrustIndex);
  x_filter_.Predict(One(pitch_c));
  y_filter_.Predict(One(roll_c));
  z_filter_.Predict(One(delta_thrust_n));
  x_filter_.Update(One(position_m.x()));
  y_filter_.Update(One(position_m.y()));
  z_filter_.Update(One(position_m.z()));
  if (attitude_rad) {
    x_filter_.Update(One((*attitude_rad)(1)), attitude_H_, attitude_R_);
    y_filter_.Update(One((*attitude_rad)(0)), attitude_H_, attitude_R_);
  }
  Publish();
}

void StateEstimator::Publish() {
  if (config_.kind == EstimatorKind::kAlphaBeta) {
    estimate_.state.head<3>() = last_position_m_;
    estimate_.state.tail<3>() = alpha_beta_.velocity();
    estimate_.attitude_rad = last_attitude_rad_;
    estimate_.position_std_m.setConstant(PositionNoise(config_));
    return;
  }
  const LinearKalmanFilter* filters[3] = {&x_filter_, &y_filter_, &z_filter_};
  for (int i = 0; i < 3; ++i) {
    estimate_.state(i) = filters[i]->state()(0);
    estimate_.state(3 + i) = filters[i]->state()(1);
    estimate_.position_std_m(i) = std::sqrt(std::max(0.0, filters[i]->covariance()(0, 0)));
  }
  estimate_.attitude_rad = Eigen::Vector2d(y_filter_.state()(2), x_filter_.state()(2));
}

}  // namespace skyshield::estimation
