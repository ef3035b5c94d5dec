#include "sim/rk4.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "dynamics/nonlinear_model.h"
#include "dynamics/quadrotor_params.h"

namespace skyshield::sim {
namespace {

TEST(Rk4Test, FreeFallIsExact) {
  // ż = v, v̇ = −g: the solution is a quadratic, which RK4 integrates exactly for any step.
  const double g = 9.81;
  const auto f = [g](const Eigen::Vector2d& s) { return Eigen::Vector2d(s(1), -g); };
  Eigen::Vector2d s(2.0, 0.5);
  const double h = 0.1;
  for (int k = 0; k < 7; ++k) s = Rk4Step(f, s, h);
  const double t = 0.7;
  EXPECT_NEAR(s(0), 2.0 + 0.5 * t - 0.5 * g * t * t, 1e-13);
  EXPECT_NEAR(s(1), 0.5 - g * t, 1e-13);
}

TEST(Rk4Test, ConstantTiltAccelerationOfPaperEq15IsExact) {
  // Paper eq. (15) with a constant input: a constant acceleration a = f(x, u) − [v; 0], so
  // p(t) = p₀ + v₀ t + a t²/2 exactly.
  const dynamics::QuadrotorParams params;
  const dynamics::Input u(0.34, 0.1, -0.2);
  const auto f = [&](const dynamics::State& x) {
    return dynamics::NonlinearDerivative(params, x, u);
  };
  dynamics::State x0;
  x0 << 0.1, -0.2, 0.5, 0.3, 0.0, -0.1;
  const Eigen::Vector3d a = f(x0).tail<3>();
  EXPECT_NEAR(a(0), 0.34 / 0.032 * std::cos(0.1) * std::sin(-0.2), 1e-12);
  EXPECT_NEAR(a(1), -0.34 / 0.032 * std::sin(0.1), 1e-12);
  dynamics::State x = x0;
  const double h = 0.05;
  for (int k = 0; k < 20; ++k) x = Rk4Step(f, x, h);
  const double t = 1.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x(i), x0(i) + x0(3 + i) * t + 0.5 * a(i) * t * t, 1e-12) << i;
    EXPECT_NEAR(x(3 + i), x0(3 + i) + a(i) * t, 1e-12) << i;
  }
}

// Error at t = 1 of the harmonic oscillator ẍ = −x from (1, 0) with n steps.
double OscillatorError(int n) {
  const auto f = [](const Eigen::Vector2d& s) { return Eigen::Vector2d(s(1), -s(0)); };
  Eigen::Vector2d s(1.0, 0.0);
  const double h = 1.0 / n;
  for (int k = 0; k < n; ++k) s = Rk4Step(f, s, h);
  return (s - Eigen::Vector2d(std::cos(1.0), -std::sin(1.0))).norm();
}

TEST(Rk4Test, GlobalErrorIsFourthOrder) {
  const double e10 = OscillatorError(10), e20 = OscillatorError(20), e40 = OscillatorError(40);
  EXPECT_NEAR(std::log2(e10 / e20), 4.0, 0.1);
  EXPECT_NEAR(std::log2(e20 / e40), 4.0, 0.1);
}

TEST(Rk4Test, StageObserverWeightsIntegrateTheDerivative) {
  // Weights h/6, h/3, h/3, h/6 applied to the stage derivatives reproduce the step's increment.
  const auto f = [](const Eigen::Vector2d& s) { return Eigen::Vector2d(s(1), -std::sin(s(0))); };
  const Eigen::Vector2d s0(0.4, 0.1);
  Eigen::Vector2d increment = Eigen::Vector2d::Zero();
  double total_weight = 0.0;
  const Eigen::Vector2d s1 = Rk4Step(f, s0, 0.01, [&](const Eigen::Vector2d& k, double w) {
    increment += w * k;
    total_weight += w;
  });
  EXPECT_NEAR(total_weight, 0.01, 1e-17);
  EXPECT_NEAR((s1 - s0 - increment).norm(), 0.0, 1e-17);
}

}  // namespace
}  // namespace skyshield::sim
