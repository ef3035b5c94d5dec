#include "estimation/state_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace skyshield::estimation {
namespace {

const dynamics::QuadrotorParams kQuad;

StateEstimatorConfig NoiseFreeConfig() {
  StateEstimatorConfig c;
  c.position_noise_std_m = 0.0;
  c.attitude_noise_std_rad = 0.0;
  return c;
}

// The hover-linear plant with the attitude lag, integrated with RK4 at 1/100 of a sample (independent of the
// filter's exact zero-order-hold discretization): ṗ = v, v̇ = [g θ, −g φ, δf/m], φ̇ = (φ_c − φ)/τ, θ̇ likewise.
struct LagPlant {
  Eigen::Matrix<double, 8, 1> s = Eigen::Matrix<double, 8, 1>::Zero();  // p, v, φ, θ

  void Advance(const dynamics::Input& u, double T, double tau) {
    const auto f = [&](const Eigen::Matrix<double, 8, 1>& x) {
      Eigen::Matrix<double, 8, 1> d;
      d.head<3>() = x.segment<3>(3);
      d(3) = kQuad.gravity_mps2 * x(7);
      d(4) = -kQuad.gravity_mps2 * x(6);
      d(5) = (u(0) - kQuad.HoverInput()(0)) / kQuad.mass_kg;
      d(6) = (u(1) - x(6)) / tau;
      d(7) = (u(2) - x(7)) / tau;
      return d;
    };
    const int n = 100;
    const double h = T / n;
    for (int i = 0; i < n; ++i) {
      const auto k1 = f(s), k2 = f(s + h / 2 * k1), k3 = f(s + h / 2 * k2), k4 = f(s + h * k3);
      s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
};

TEST(StateEstimator, FollowsTheLagModelExactlyWithoutNoise) {
  // With exact samples of the plant it assumes, every innovation is zero: the estimate is the plant's state. This
  // pins the signs (x per pitch +g, y per roll −g, z per thrust deviation) and the discretization.
  const StateEstimatorConfig c = NoiseFreeConfig();
  StateEstimator e(c, kQuad);
  LagPlant plant;
  e.Reset(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  const dynamics::Input u = kQuad.HoverInput() + dynamics::Input(0.01, 0.05, -0.08);
  for (int k = 0; k < 200; ++k) {
    plant.Advance(u, c.sample_period_s, c.attitude_time_constant_s);
    e.Step(u, plant.s.head<3>(), Eigen::Vector2d(plant.s(6), plant.s(7)));
  }
  EXPECT_GT(plant.s.segment<3>(3).norm(), 0.5);  // it really moved (0.74 m/s after 0.8 s)
  EXPECT_LT((e.estimate().state.head<3>() - plant.s.head<3>()).norm(), 1e-9);
  EXPECT_LT((e.estimate().state.tail<3>() - plant.s.segment<3>(3)).norm(), 1e-9);
  EXPECT_LT((e.estimate().attitude_rad - plant.s.tail<2>()).norm(), 1e-9);
}

// One seeded flight of the lag plant with an Ornstein–Uhlenbeck push of the filter's own parameters, a varying
// command, position noise 0.3 mm and attitude noise 1 mrad. Returns the velocity error RMS of an estimator, and
// the share of samples whose true position lies within 3 σ of the estimate (per axis, all three).
struct FlightErrors {
  double velocity_rms_mps = 0.0;
  double within_3_sigma = 0.0;
};

FlightErrors FlyAndMeasure(const StateEstimatorConfig& c) {
  StateEstimator e(c, kQuad);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  LagPlant plant;
  Eigen::Vector3d air = Eigen::Vector3d::Zero();
  const double T = c.sample_period_s;
  const double decay = std::exp(-T / c.air_correlation_time_s);
  e.Reset(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  double sum2 = 0.0;
  int inside = 0, n = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * T;
    const dynamics::Input u = kQuad.HoverInput() + dynamics::Input(0.005 * std::sin(0.7 * t), 0.04 * std::sin(1.3 * t),
                                                                   0.04 * std::cos(0.9 * t));
    plant.Advance(u, T, c.attitude_time_constant_s);
    for (int i = 0; i < 3; ++i) {
      air(i) = decay * air(i) + c.air_accel_std_mps2(i) * std::sqrt(1.0 - decay * decay) * normal(rng);
      plant.s(i) += air(i) * T * T / 2.0;
      plant.s(3 + i) += air(i) * T;
    }
    Eigen::Vector3d z = plant.s.head<3>();
    for (int i = 0; i < 3; ++i) z(i) += 3e-4 * normal(rng);
    const Eigen::Vector2d att(plant.s(6) + 1e-3 * normal(rng), plant.s(7) + 1e-3 * normal(rng));
    e.Step(u, z, att);
    if (k < 500) continue;  // past the start
    sum2 += (e.estimate().state.tail<3>() - plant.s.segment<3>(3)).squaredNorm();
    const Eigen::Vector3d error = (e.estimate().state.head<3>() - plant.s.head<3>()).cwiseAbs();
    inside += (error.array() <= 3.0 * e.estimate().position_std_m.array()).all() ? 1 : 0;
    ++n;
  }
  return {std::sqrt(sum2 / (3.0 * n)), static_cast<double>(inside) / n};
}

TEST(StateEstimator, KalmanBeatsTheAlphaBetaTrackerOnThePlantItModels) {
  StateEstimatorConfig kalman;
  kalman.white_accel_std_mps2 = 0.1;
  StateEstimatorConfig alpha_beta = kalman;
  alpha_beta.kind = EstimatorKind::kAlphaBeta;
  alpha_beta.white_accel_std_mps2 = 0.3;
  const FlightErrors k = FlyAndMeasure(kalman);
  const FlightErrors a = FlyAndMeasure(alpha_beta);
  EXPECT_LT(k.velocity_rms_mps, 0.6 * a.velocity_rms_mps) << k.velocity_rms_mps << " vs " << a.velocity_rms_mps;
  // The covariance is honest on the model it assumes: 3 σ per axis holds jointly for ≈ 99.2 % of Gaussian errors.
  EXPECT_GT(k.within_3_sigma, 0.98);
}

TEST(StateEstimator, AlphaBetaKindIsTheAlphaBetaTracker) {
  StateEstimatorConfig c;
  c.kind = EstimatorKind::kAlphaBeta;
  StateEstimator e(c, kQuad);
  AlphaBetaFilter reference(AlphaBetaGainsFromTrackingIndex(c.white_accel_std_mps2, c.position_noise_std_m, c.sample_period_s),
                            c.sample_period_s);
  const Eigen::Vector3d start(0.1, -0.2, 0.3);
  e.Reset(start, Eigen::Vector2d(0.01, 0.02));
  reference.Reset(start);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d z = start + Eigen::Vector3d(0.001 * k, 0.0, -0.0005 * k) +
                              1e-3 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector2d att(normal(rng) * 0.01, normal(rng) * 0.01);
    e.Step(kQuad.HoverInput(), z, att);
    reference.Update(z);
    ASSERT_EQ(e.estimate().state.head<3>(), z);
    ASSERT_EQ(e.estimate().state.tail<3>(), reference.velocity());
    ASSERT_EQ(e.estimate().attitude_rad, att);
  }
}

TEST(StateEstimator, WithoutAnAttitudeSampleTheAttitudeIsPredictedFromTheCommand) {
  const StateEstimatorConfig c = NoiseFreeConfig();
  StateEstimator e(c, kQuad);
  e.Reset(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  LagPlant plant;
  const dynamics::Input u = kQuad.HoverInput() + dynamics::Input(0.0, 0.1, 0.0);
  for (int k = 0; k < 50; ++k) {
    plant.Advance(u, c.sample_period_s, c.attitude_time_constant_s);
    e.Step(u, plant.s.head<3>(), std::nullopt);
  }
  // 0.2 s = 4 τ: the roll has reached 1 − e^{−4} of the command.
  EXPECT_NEAR(e.estimate().attitude_rad(0), 0.1 * (1.0 - std::exp(-4.0)), 1e-6);
}

TEST(StateEstimator, RejectsNonFiniteSamplesAndKeepsTheEstimate) {
  StateEstimator e(StateEstimatorConfig{}, kQuad);
  e.Reset(Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Vector2d::Zero());
  const StateEstimate before = e.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(e.Step(dynamics::Input(nan, 0, 0), Eigen::Vector3d::Zero(), std::nullopt), std::invalid_argument);
  EXPECT_THROW(e.Step(kQuad.HoverInput(), Eigen::Vector3d(0, nan, 0), std::nullopt), std::invalid_argument);
  EXPECT_THROW(e.Step(kQuad.HoverInput(), Eigen::Vector3d::Zero(), Eigen::Vector2d(nan, 0)), std::invalid_argument);
  EXPECT_THROW(e.Reset(Eigen::Vector3d(nan, 0, 0), Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_EQ(e.estimate().state, before.state);
}

TEST(StateEstimatorConfig, ValidateRejectsEachBadValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto expect_bad = [](auto mutate) {
    StateEstimatorConfig c;
    mutate(c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
    EXPECT_THROW(StateEstimator(c, kQuad), std::invalid_argument);
  };
  expect_bad([](StateEstimatorConfig& c) { c.kind = static_cast<EstimatorKind>(7); });
  expect_bad([](StateEstimatorConfig& c) { c.sample_period_s = 0.0; });
  expect_bad([&](StateEstimatorConfig& c) { c.sample_period_s = nan; });
  expect_bad([](StateEstimatorConfig& c) { c.position_noise_std_m = -1e-3; });
  expect_bad([](StateEstimatorConfig& c) { c.attitude_noise_std_rad = -1e-3; });
  expect_bad([](StateEstimatorConfig& c) { c.white_accel_std_mps2 = 0.0; });
  expect_bad([](StateEstimatorConfig& c) { c.attitude_time_constant_s = -0.05; });
  expect_bad([](StateEstimatorConfig& c) { c.attitude_process_std_rad = -1.0; });
  expect_bad([](StateEstimatorConfig& c) { c.air_accel_std_mps2.z() = 0.0; });
  expect_bad([](StateEstimatorConfig& c) { c.air_correlation_time_s = 0.0; });
  EXPECT_NO_THROW(StateEstimatorConfig{}.Validate());
}

}  // namespace
}  // namespace skyshield::estimation
