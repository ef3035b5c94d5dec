// The Kalman filter and its per-axis drone models: an analytic scalar case, the α-β tracker's gains as an
// independent reference for the white-noise-acceleration model (Kalata 1984), statistical consistency (NEES) on
// seeded trajectories of the exact models, the attitude-lag model beating the input-blind tracker on a plant
// with a lag, and every precondition.
#include "estimation/linear_kalman_filter.h"

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "estimation/axis_models.h"
#include "estimation/alpha_beta_filter.h"

namespace skyshield::estimation {
namespace {

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

TEST(LinearKalmanFilter, ScalarRandomWalkConvergesToTheRiccatiSolution) {
  // x_{k+1} = x_k + w, z = x + n: the predicted variance solves P⁻ = P⁻ r / (P⁻ + r) + q, i.e.
  // P⁻ = (q + √(q² + 4 q r)) / 2, and K = P⁻ / (P⁻ + r).
  const double q = 0.3, r = 2.0;
  LinearGaussianModel m;
  m.F = Eigen::MatrixXd::Identity(1, 1);
  m.B = Eigen::MatrixXd::Zero(1, 0);
  m.Q = Eigen::MatrixXd::Constant(1, 1, q);
  m.H = Eigen::MatrixXd::Identity(1, 1);
  m.R = Eigen::MatrixXd::Constant(1, 1, r);
  LinearKalmanFilter f(m);
  f.Reset(Vec({0.0}), Eigen::MatrixXd::Constant(1, 1, 100.0));
  for (int k = 0; k < 200; ++k) {
    f.Predict(Eigen::VectorXd(0));
    f.Update(Vec({1.0}));
  }
  const double predicted = (q + std::sqrt(q * q + 4.0 * q * r)) / 2.0;
  EXPECT_NEAR(f.gain()(0, 0), predicted / (predicted + r), 1e-12);
  EXPECT_NEAR(f.covariance()(0, 0), predicted * r / (predicted + r), 1e-12);
  EXPECT_NEAR(f.state()(0), 1.0, 1e-9);  // a constant measurement is tracked exactly
}

TEST(LinearKalmanFilter, WhiteNoiseAccelerationGainIsTheAlphaBetaTrackersForAnyTrackingIndex) {
  for (const double accel_std : {0.05, 0.3, 2.0, 20.0}) {
    for (const double noise_std : {0.0003, 0.002}) {
      const double T = 0.004;
      LinearKalmanFilter f(WhiteNoiseAccelerationAxis(T, accel_std, noise_std));
      f.Reset(Vec({0.0, 0.0}), Eigen::Matrix2d::Identity());
      for (int k = 0; k < 20000; ++k) {
        f.Predict(Eigen::VectorXd(0));
        f.Update(Vec({0.0}));
      }
      const AlphaBetaGains ab = AlphaBetaGainsFromTrackingIndex(accel_std, noise_std, T);
      EXPECT_NEAR(f.gain()(0, 0), ab.alpha, 1e-9 * std::max(1.0, ab.alpha)) << accel_std << " " << noise_std;
      EXPECT_NEAR(f.gain()(1, 0) * T, ab.beta, 1e-9 * std::max(1.0, ab.beta)) << accel_std << " " << noise_std;
    }
  }
}

/// A square root of a positive semidefinite matrix (eigenvalues clamped at 0: Q may be singular).
Eigen::MatrixXd SqrtPsd(const Eigen::MatrixXd& Q) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

/// Simulates the exact model with its own noise and returns the mean normalized estimation error squared,
/// (x − x̂)ᵀ P⁻¹ (x − x̂), over `steps` after a burn-in: n for a consistent filter.
double MeanNees(const LinearGaussianModel& m, int steps, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Index n = m.F.rows();
  const Eigen::MatrixXd Lq = SqrtPsd(m.Q);
  const double r_std = std::sqrt(m.R(0, 0));
  LinearKalmanFilter f(m);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  f.Reset(x, Eigen::MatrixXd::Identity(n, n) * 1e-6);
  double sum = 0.0;
  int counted = 0;
  for (int k = 0; k < steps; ++k) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.B.cols());
    if (u.size() > 0) u(0) = 0.1 * std::sin(0.01 * k);  // a commanded attitude that moves
    Eigen::VectorXd w(n);
    for (Eigen::Index i = 0; i < n; ++i) w(i) = normal(rng);
    x = m.F * x + m.B * u + Lq * w;
    f.Predict(u);
    f.Update(m.H * x + Vec({r_std * normal(rng)}));
    if (k < 200) continue;
    const Eigen::VectorXd e = x - f.state();
    sum += e.dot(f.covariance().ldlt().solve(e));
    ++counted;
  }
  return sum / counted;
}

TEST(LinearKalmanFilter, IsConsistentOnTrajectoriesOfItsOwnModel) {
  // 20,000 samples of a χ²_n variable (correlated in time): the mean is n within a few percent; a filter whose
  // P were off by a factor of 1.2 or more either way would miss the 10 % band.
  const double T = 0.02;
  for (unsigned seed : {1u, 2u, 3u}) {
    EXPECT_NEAR(MeanNees(WhiteNoiseAccelerationAxis(T, 0.5, 0.001), 20200, seed), 2.0, 0.2) << seed;
    EXPECT_NEAR(MeanNees(AttitudeLagAxis(T, 0.05, 9.81, 0.3, 0.002, 0.001), 20200, seed), 3.0, 0.3) << seed;
  }
}

/// A seeded run of `plant` (its own process noise) under the input u(k): the inputs, the measured positions
/// and the true velocities.
struct Trajectory {
  std::vector<Eigen::VectorXd> u, z;
  std::vector<double> v;
};

Trajectory Simulate(const LinearGaussianModel& plant, int steps, unsigned seed, const std::function<double(int)>& input) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Index n = plant.F.rows();
  const Eigen::MatrixXd Lq = SqrtPsd(plant.Q);
  const double noise = std::sqrt(plant.R(0, 0));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd u = Vec({input(k)});
    Eigen::VectorXd w(n);
    for (Eigen::Index i = 0; i < n; ++i) w(i) = normal(rng);
    x = plant.F * x + plant.B * u + Lq * w;
    t.u.push_back(u);
    t.z.push_back(Vec({x(0) + noise * normal(rng)}));
    t.v.push_back(x(1));
  }
  return t;
}

/// The velocity error RMS of a filter on `model` along `t` (fed the input only if the model has one).
double VelocityErrorRms(const LinearGaussianModel& model, const Trajectory& t) {
  LinearKalmanFilter f(model);
  const Eigen::Index n = model.F.rows();
  f.Reset(Eigen::VectorXd::Zero(n), Eigen::MatrixXd::Identity(n, n) * 1e-6);
  double sum = 0.0;
  for (size_t k = 0; k < t.v.size(); ++k) {
    f.Predict(model.B.cols() > 0 ? t.u[k] : Eigen::VectorXd(0));
    f.Update(t.z[k]);
    sum += std::pow(f.state()(1) - t.v[k], 2);
  }
  return std::sqrt(sum / static_cast<double>(t.v.size()));
}

TEST(LinearKalmanFilter, TheAttitudeLagModelEstimatesVelocityBetterThanTheInputBlindTracker) {
  // The plant: the lag model with small noise, driven by a commanded attitude that steps every second.
  const double T = 0.02, tau = 0.05, g = 9.81, noise = 0.0005;
  const LinearGaussianModel plant = AttitudeLagAxis(T, tau, g, 0.1, 0.0005, noise);
  const Trajectory t = Simulate(plant, 3000, 7, [](int k) { return (k / 50) % 2 == 0 ? 0.05 : -0.05; });
  // The input-blind tracker, tuned for the manoeuvres' accelerations.
  EXPECT_LT(VelocityErrorRms(plant, t), 0.5 * VelocityErrorRms(WhiteNoiseAccelerationAxis(T, 2.0, noise), t));
}

TEST(LinearKalmanFilter, CovarianceStaysSymmetricPositiveDefinite) {
  LinearKalmanFilter f(AttitudeLagAxis(0.02, 0.05, -9.81, 0.3, 0.001, 0.0003));
  f.Reset(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  for (int k = 0; k < 1000; ++k) {
    f.Predict(Vec({0.01}));
    if (k % 3 == 0) f.Update(Vec({0.0}));  // measurements at a third of the rate
    ASSERT_LT((f.covariance() - f.covariance().transpose()).norm(), 1e-15);
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(f.covariance()).eigenvalues().minCoeff(), 0.0) << k;
  }
}

TEST(LinearKalmanFilter, EveryPreconditionThrowsAndBadSamplesLeaveTheEstimateUnchanged) {
  LinearGaussianModel m = WhiteNoiseAccelerationAxis(0.02, 0.5, 0.001);
  LinearGaussianModel bad = m;
  bad.F = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(LinearKalmanFilter{bad}, std::invalid_argument);
  bad = m;
  bad.Q(0, 1) += 1.0;  // asymmetric
  EXPECT_THROW(LinearKalmanFilter{bad}, std::invalid_argument);
  bad = m;
  bad.Q = -m.Q;  // not PSD
  EXPECT_THROW(LinearKalmanFilter{bad}, std::invalid_argument);
  bad = m;
  bad.R(0, 0) = 0.0;  // not PD
  EXPECT_THROW(LinearKalmanFilter{bad}, std::invalid_argument);
  bad = m;
  bad.H(0, 0) = std::nan("");
  EXPECT_THROW(LinearKalmanFilter{bad}, std::invalid_argument);
  EXPECT_THROW(WhiteNoiseAccelerationAxis(0.0, 0.5, 0.001), std::invalid_argument);
  EXPECT_THROW(AttitudeLagAxis(0.02, -0.05, 9.81, 0.3, 0.001, 0.001), std::invalid_argument);
  EXPECT_THROW(AttitudeLagAxis(0.02, 0.05, 0.0, 0.3, 0.001, 0.001), std::invalid_argument);
  EXPECT_THROW(AttitudeLagAxis(0.02, 0.05, 9.81, 0.3, -1.0, 0.001), std::invalid_argument);

  LinearKalmanFilter f(m);
  f.Reset(Vec({1.0, 2.0}), Eigen::Matrix2d::Identity());
  EXPECT_THROW(f.Update(Vec({std::nan("")})), std::invalid_argument);
  EXPECT_THROW(f.Update(Vec({1.0, 2.0})), std::invalid_argument);
  EXPECT_THROW(f.Predict(Vec({1.0})), std::invalid_argument);  // this model has no input
  EXPECT_THROW(f.Reset(Vec({1.0}), Eigen::Matrix2d::Identity()), std::invalid_argument);
  EXPECT_THROW(f.Reset(Vec({1.0, 2.0}), Eigen::Matrix2d{{1.0, 0.5}, {0.0, 1.0}}), std::invalid_argument);
  EXPECT_EQ(f.state(), Vec({1.0, 2.0}));
  EXPECT_EQ(f.covariance(), Eigen::MatrixXd(Eigen::Matrix2d::Identity()));
}

TEST(AxisModels, TheLagModelIsTheExactDiscretizationOfItsODE) {
  // With θ_c held, θ relaxes as e^{−T/τ}, and p, v follow by integration: compare with a fine RK4-free
  // closed form. θ(T) = θ_c + (θ0 − θ_c) e^{−T/τ}; v(T) = v0 + a [θ_c T + (θ0 − θ_c) τ (1 − e^{−T/τ})].
  const double T = 0.02, tau = 0.05, a = 9.81;
  const LinearGaussianModel m = AttitudeLagAxis(T, tau, a, 0.3, 0.0, 0.001);
  const Eigen::Vector3d x0(0.1, 0.2, 0.03);
  const double tc = -0.04;
  const Eigen::Vector3d x1 = m.F * x0 + m.B * Vec({tc});
  const double e = std::exp(-T / tau);
  EXPECT_NEAR(x1(2), tc + (x0(2) - tc) * e, 1e-14);
  EXPECT_NEAR(x1(1), x0(1) + a * (tc * T + (x0(2) - tc) * tau * (1.0 - e)), 1e-13);
  const double p = x0(0) + x0(1) * T + a * (tc * T * T / 2.0 + (x0(2) - tc) * tau * (T - tau * (1.0 - e)));
  EXPECT_NEAR(x1(0), p, 1e-14);
}

TEST(AxisModels, TheAirStateDecaysAsItsCorrelationTimeSaysAndPushesTheVelocity) {
  const double T = 0.02, tau = 0.05, tau_a = 0.2, a = 9.81;
  const LinearGaussianModel m = AttitudeLagAirAxis(T, tau, a, tau_a, 0.35, 0.1, 0.0, 0.001);
  EXPECT_NEAR(m.F(3, 3), std::exp(-T / tau_a), 1e-14);
  // With θ = θ_c = 0, v gains ∫ a0 e^{−s/τ_a} ds = a0 τ_a (1 − e^{−T/τ_a}).
  const Eigen::Vector4d x1 = m.F * Eigen::Vector4d(0.0, 0.0, 0.0, 0.5);
  EXPECT_NEAR(x1(1), 0.5 * tau_a * (1.0 - std::exp(-T / tau_a)), 1e-13);
  EXPECT_NEAR(m.Q(3, 3), 0.35 * 0.35 * (1.0 - std::exp(-2.0 * T / tau_a)), 1e-15);
  // The upper-left block is the lag model's.
  const LinearGaussianModel lag = AttitudeLagAxis(T, tau, a, 0.1, 0.0, 0.001);
  EXPECT_LT((m.F.topLeftCorner<3, 3>() - lag.F).norm(), 1e-13);
  EXPECT_THROW(AttitudeLagAirAxis(T, tau, a, 0.0, 0.35, 0.1, 0.0, 0.001), std::invalid_argument);
  EXPECT_THROW(AttitudeLagAirAxis(T, tau, a, tau_a, -0.35, 0.1, 0.0, 0.001), std::invalid_argument);
}

TEST(LinearKalmanFilter, ModellingTheAirBeatsTreatingItAsWhiteNoiseOnAPlantWithColouredAir) {
  const double T = 0.02, tau = 0.05, tau_a = 0.2, g = 9.81, noise = 0.0003;
  const LinearGaussianModel plant = AttitudeLagAirAxis(T, tau, g, tau_a, 0.35, 0.01, 0.0002, noise);
  const Trajectory t = Simulate(plant, 5000, 11, [](int k) { return 0.02 * std::sin(0.05 * k); });
  EXPECT_LT(VelocityErrorRms(plant, t), VelocityErrorRms(AttitudeLagAxis(T, tau, g, 0.3, 0.0002, noise), t));
}

}  // namespace
}  // namespace skyshield::estimation
