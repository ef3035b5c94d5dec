#include "estimation/axis_models.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dynamics/linear_model.h"

namespace skyshield::estimation {
namespace {

void RequirePositive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("axis model: ") + what + " must be finite and > 0, got " + std::to_string(v));
  }
}

/// σ_a² G Gᵀ with G = [T²/2, T]: a piecewise-constant acceleration over one period.
Eigen::Matrix2d WhiteAccelerationCovariance(double T, double accel_std) {
  const Eigen::Vector2d G(T * T / 2.0, T);
  return accel_std * accel_std * G * G.transpose();
}

}  // namespace

LinearGaussianModel WhiteNoiseAccelerationAxis(double period_s, double accel_std_mps2, double measurement_std_m) {
  RequirePositive(period_s, "period_s");
  RequirePositive(accel_std_mps2, "accel_std_mps2");
  RequirePositive(measurement_std_m, "measurement_std_m");
  LinearGaussianModel m;
  m.F = Eigen::Matrix2d{{1.0, period_s}, {0.0, 1.0}};
  m.B = Eigen::MatrixXd::Zero(2, 0);
  m.Q = WhiteAccelerationCovariance(period_s, accel_std_mps2);
  m.H = Eigen::RowVector2d(1.0, 0.0);
  m.R = Eigen::MatrixXd::Constant(1, 1, measurement_std_m * measurement_std_m);
  m.Validate();
  return m;
}

LinearGaussianModel AttitudeLagAxis(double period_s, double time_constant_s, double accel_per_attitude_mps2,
                                    double accel_std_mps2, double attitude_std_rad, double measurement_std_m) {
  RequirePositive(period_s, "period_s");
  RequirePositive(time_constant_s, "time_constant_s");
  RequirePositive(accel_std_mps2, "accel_std_mps2");
  RequirePositive(measurement_std_m, "measurement_std_m");
  if (!std::isfinite(attitude_std_rad) || attitude_std_rad < 0.0) {
    throw std::invalid_argument("axis model: attitude_std_rad must be finite and >= 0, got " + std::to_string(attitude_std_rad));
  }
  if (!std::isfinite(accel_per_attitude_mps2) || accel_per_attitude_mps2 == 0.0) {
    throw std::invalid_argument("axis model: accel_per_attitude_mps2 must be finite and non-zero, got " +
                                std::to_string(accel_per_attitude_mps2));
  }
  // ṗ = v, v̇ = a_θ θ, θ̇ = (θ_c − θ)/τ
  dynamics::ContinuousLinearModel c;
  c.A = Eigen::Matrix3d{{0.0, 1.0, 0.0}, {0.0, 0.0, accel_per_attitude_mps2}, {0.0, 0.0, -1.0 / time_constant_s}};
  c.B = Eigen::Vector3d(0.0, 0.0, 1.0 / time_constant_s);
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeZeroOrderHold(c, period_s);
  LinearGaussianModel m;
  m.F = d.A_d;
  m.B = d.B_d;
  m.Q = Eigen::MatrixXd::Zero(3, 3);
  m.Q.topLeftCorner<2, 2>() = WhiteAccelerationCovariance(period_s, accel_std_mps2);
  m.Q(2, 2) = attitude_std_rad * attitude_std_rad;
  m.H = Eigen::RowVector3d(1.0, 0.0, 0.0);
  m.R = Eigen::MatrixXd::Constant(1, 1, measurement_std_m * measurement_std_m);
  m.Validate();
  return m;
}

LinearGaussianModel AttitudeLagAirAxis(double period_s, double time_constant_s, double accel_per_attitude_mps2,
                                       double air_correlation_time_s, double air_accel_std_mps2, double accel_std_mps2,
                                       double attitude_std_rad, double measurement_std_m) {
  RequirePositive(air_correlation_time_s, "air_correlation_time_s");
  RequirePositive(air_accel_std_mps2, "air_accel_std_mps2");
  const LinearGaussianModel lag =
      AttitudeLagAxis(period_s, time_constant_s, accel_per_attitude_mps2, accel_std_mps2, attitude_std_rad, measurement_std_m);
  // ṗ = v, v̇ = a_θ θ + a, θ̇ = (θ_c − θ)/τ, ȧ = −a/τ_a
  dynamics::ContinuousLinearModel c;
  c.A = Eigen::Matrix4d::Zero();
  c.A(0, 1) = 1.0;
  c.A(1, 2) = accel_per_attitude_mps2;
  c.A(1, 3) = 1.0;
  c.A(2, 2) = -1.0 / time_constant_s;
  c.A(3, 3) = -1.0 / air_correlation_time_s;
  c.B = Eigen::Vector4d(0.0, 0.0, 1.0 / time_constant_s, 0.0);
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeZeroOrderHold(c, period_s);
  LinearGaussianModel m;
  m.F = d.A_d;
  m.B = d.B_d;
  m.Q = Eigen::MatrixXd::Zero(4, 4);
  m.Q.topLeftCorner<3, 3>() = lag.Q;
  // The exact one-step variance of an OU process: σ² (1 − e^{−2T/τ_a}).
  m.Q(3, 3) = air_accel_std_mps2 * air_accel_std_mps2 * (1.0 - std::exp(-2.0 * period_s / air_correlation_time_s));
  m.H = Eigen::RowVector4d(1.0, 0.0, 0.0, 0.0);
  m.R = lag.R;
  m.Validate();
  return m;
}

}  // namespace skyshield::estimation

namespace skyshield::estimation {

LinearGaussianModel ThrustAirAxis(double period_s, double mass_kg, double air_correlation_time_s,
                                  double air_accel_std_mps2, double accel_std_mps2, double measurement_std_m) {
  RequirePositive(period_s, "period_s");
  RequirePositive(mass_kg, "mass_kg");
  RequirePositive(air_correlation_time_s, "air_correlation_time_s");
  RequirePositive(air_accel_std_mps2, "air_accel_std_mps2");
  RequirePositive(accel_std_mps2, "accel_std_mps2");
  RequirePositive(measurement_std_m, "measurement_std_m");
  // ṗ = v, v̇ = δf_T / m + a, ȧ = −a/τ_a
  dynamics::ContinuousLinearModel c;
  c.A = Eigen::Matrix3d{{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 0.0, -1.0 / air_correlation_time_s}};
  c.B = Eigen::Vector3d(0.0, 1.0 / mass_kg, 0.0);
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeZeroOrderHold(c, period_s);
  LinearGaussianModel m;
  m.F = d.A_d;
  m.B = d.B_d;
  m.Q = Eigen::MatrixXd::Zero(3, 3);
  m.Q.topLeftCorner<2, 2>() = WhiteAccelerationCovariance(period_s, accel_std_mps2);
  m.Q(2, 2) = air_accel_std_mps2 * air_accel_std_mps2 * (1.0 - std::exp(-2.0 * period_s / air_correlation_time_s));
  m.H = Eigen::RowVector3d(1.0, 0.0, 0.0);
  m.R = Eigen::MatrixXd::Constant(1, 1, measurement_std_m * measurement_std_m);
  m.Validate();
  return m;
}

}  // namespace skyshield::estimation
