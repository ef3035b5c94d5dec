#include "estimation/alpha_beta_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>

namespace skyshield::estimation {
namespace {

// The steady-state Kalman gain of x_{k+1} = F x_k + w, z = H x + n for the discrete white-noise
// acceleration model (Bar-Shalom et al. 2001, §6.3.3), by iterating the Riccati recursion: an
// independent route to the α-β gains.
Eigen::Vector2d SteadyStateKalmanGain(double sigma_a, double sigma_n, double T) {
  Eigen::Matrix2d F;
  F << 1.0, T, 0.0, 1.0;
  const Eigen::Vector2d G(T * T / 2.0, T);
  const Eigen::Matrix2d Q = sigma_a * sigma_a * G * G.transpose();
  const Eigen::RowVector2d H(1.0, 0.0);
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  Eigen::Vector2d K = Eigen::Vector2d::Zero();
  for (int k = 0; k < 200000; ++k) {
    const Eigen::Matrix2d P_prior = F * P * F.transpose() + Q;
    const double S = (H * P_prior * H.transpose())(0, 0) + sigma_n * sigma_n;
    const Eigen::Vector2d K_next = P_prior * H.transpose() / S;
    P = (Eigen::Matrix2d::Identity() - K_next * H) * P_prior;
    if ((K_next - K).norm() < 1e-16) break;
    K = K_next;
  }
  return K;
}

TEST(AlphaBetaGainsTest, EqualTheSteadyStateKalmanGains) {
  for (const auto& [sigma_a, sigma_n, T] :
       {std::tuple{0.3, 3e-4, 0.004}, std::tuple{2.0, 1e-3, 0.01}, std::tuple{0.05, 1e-4, 0.02}}) {
    const AlphaBetaGains g = AlphaBetaGainsFromTrackingIndex(sigma_a, sigma_n, T);
    const Eigen::Vector2d K = SteadyStateKalmanGain(sigma_a, sigma_n, T);
    EXPECT_NEAR(g.alpha, K(0), 1e-9) << sigma_a;
    EXPECT_NEAR(g.beta, K(1) * T, 1e-9) << sigma_a;
  }
}

TEST(AlphaBetaGainsTest, ThrowsOnNonPositiveArguments) {
  EXPECT_THROW(AlphaBetaGainsFromTrackingIndex(0.0, 1e-3, 0.01), std::invalid_argument);
  EXPECT_THROW(AlphaBetaGainsFromTrackingIndex(1.0, -1e-3, 0.01), std::invalid_argument);
  EXPECT_THROW(AlphaBetaGainsFromTrackingIndex(1.0, 1e-3, std::nan("")), std::invalid_argument);
}

TEST(AlphaBetaFilterTest, TracksConstantVelocityWithoutSteadyStateError) {
  const double T = 0.004;
  AlphaBetaFilter f(AlphaBetaGainsFromTrackingIndex(0.3, 3e-4, T), T);
  const Eigen::Vector3d v(0.3, -0.2, 0.05);
  f.Reset(Eigen::Vector3d::Zero());
  for (int k = 1; k <= 5000; ++k) f.Update(v * (k * T));
  EXPECT_LT((f.velocity() - v).norm(), 1e-9);
  EXPECT_LT((f.position() - v * (5000 * T)).norm(), 1e-9);
}

TEST(AlphaBetaFilterTest, FiltersMeasurementNoise) {
  // With σ_n = 0.3 mm at 250 Hz and σ_a = 0.3 m/s² the velocity noise is a few mm/s, far below the
  // 0.1 m/s of a finite difference.
  const double T = 0.004, sigma_n = 3e-4;
  AlphaBetaFilter f(AlphaBetaGainsFromTrackingIndex(0.3, sigma_n, T), T);
  f.Reset(Eigen::Vector3d::Zero());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, sigma_n);
  double sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 100000; ++k) {
    f.Update(Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    if (k > 1000) {
      sum2 += f.velocity().squaredNorm() / 3.0;
      ++n;
    }
  }
  const double velocity_std = std::sqrt(sum2 / n);
  EXPECT_LT(velocity_std, 0.005);
  EXPECT_GT(velocity_std, 0.0005);
}

TEST(AlphaBetaFilterTest, ThrowsOutsideTheStabilityRegionOrOnBadInput) {
  EXPECT_THROW(AlphaBetaFilter({0.0, 0.1}, 0.01), std::invalid_argument);
  EXPECT_THROW(AlphaBetaFilter({2.0, 0.1}, 0.01), std::invalid_argument);
  EXPECT_THROW(AlphaBetaFilter({0.5, 0.0}, 0.01), std::invalid_argument);
  EXPECT_THROW(AlphaBetaFilter({0.5, 3.0}, 0.01), std::invalid_argument);  // β >= 4 − 2α
  EXPECT_THROW(AlphaBetaFilter({0.5, 0.1}, 0.0), std::invalid_argument);
  AlphaBetaFilter f({0.5, 0.1}, 0.01);
  EXPECT_THROW(f.Reset(Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_THROW(f.Update(Eigen::Vector3d(0, std::nan(""), 0)), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::estimation
