#include "dynamics/linear_model.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace skyshield::dynamics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(LinearModelTest, LinearizeAtHoverHasThePapersMatrices) {
  QuadrotorParams p;
  p.mass_kg = 0.027;
  p.gravity_mps2 = 9.8;
  const ContinuousLinearModel m = LinearizeAtHover(p);
  Eigen::MatrixXd A_paper = Eigen::MatrixXd::Zero(6, 6);
  A_paper(0, 3) = A_paper(1, 4) = A_paper(2, 5) = 1.0;
  Eigen::MatrixXd B_paper = Eigen::MatrixXd::Zero(6, 3);
  B_paper(3, 2) = 9.8;
  B_paper(4, 1) = -9.8;
  B_paper(5, 0) = 1.0 / 0.027;
  EXPECT_EQ(m.A, A_paper);
  EXPECT_EQ(m.B, B_paper);
  EXPECT_EQ(m.A * m.A, Eigen::MatrixXd::Zero(6, 6));  // nilpotent
}

TEST(LinearModelTest, ZeroOrderHoldOfTheDroneEqualsTheNilpotentClosedForm) {
  const QuadrotorParams p;
  const ContinuousLinearModel c = LinearizeAtHover(p);
  for (double dt : {0.001, 0.02, 0.1, 1.0}) {
    const DiscreteLinearModel d = DiscretizeZeroOrderHold(c, dt);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(6, 6);
    // A² = 0: A_d = I + A dt, B_d = (I dt + A dt²/2) B.
    const Eigen::MatrixXd A_d = I + c.A * dt;
    const Eigen::MatrixXd B_d = (I * dt + c.A * dt * dt / 2.0) * c.B;
    EXPECT_LT(MaxAbs(d.A_d - A_d), 1e-14 * MaxAbs(A_d)) << dt;
    EXPECT_LT(MaxAbs(d.B_d - B_d), 1e-14 * MaxAbs(B_d)) << dt;
    EXPECT_EQ(d.dt_s, dt);
  }
  const DiscreteLinearModel hover = DiscretizeHoverModel(p, 0.02);
  EXPECT_LT(MaxAbs(hover.A_d - DiscretizeZeroOrderHold(c, 0.02).A_d), 1e-16);
}

TEST(LinearModelTest, ZeroOrderHoldOfAScalarSystemIsTheExponentialFormula) {
  for (double a : {-3.0, -0.5, 0.7, 2.0}) {
    const ContinuousLinearModel c{Eigen::MatrixXd::Constant(1, 1, a),
                                  Eigen::MatrixXd::Constant(1, 1, 1.5)};
    const double dt = 0.3;
    const DiscreteLinearModel d = DiscretizeZeroOrderHold(c, dt);
    EXPECT_NEAR(d.A_d(0, 0), std::exp(a * dt), 1e-14);
    EXPECT_NEAR(d.B_d(0, 0), (std::exp(a * dt) - 1.0) / a * 1.5, 1e-14);
  }
}

// Classical RK4 for ẋ = A x + B u with u held.
Eigen::VectorXd IntegrateRk4(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::VectorXd x,
                             const Eigen::VectorXd& u, double t_end, int steps) {
  const double h = t_end / steps;
  const auto f = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd { return A * s + B * u; };
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1 = f(x);
    const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(LinearModelTest, ZeroOrderHoldMatchesFineRk4ForNonNilpotentSystems) {
  std::mt19937 rng(1978);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 5;
    const int k = 1 + trial % 3;
    Eigen::MatrixXd A(n, n), B(n, k);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
    ASSERT_GT(MaxAbs(A * A), 1e-3);  // not nilpotent
    Eigen::VectorXd x0(n), u(k);
    for (int i = 0; i < n; ++i) x0(i) = normal(rng);
    for (int i = 0; i < k; ++i) u(i) = normal(rng);
    const double dt = 0.25;
    const DiscreteLinearModel d = DiscretizeZeroOrderHold({A, B}, dt);
    const Eigen::VectorXd zoh = d.A_d * x0 + d.B_d * u;
    const Eigen::VectorXd rk4 = IntegrateRk4(A, B, x0, u, dt, 2000);
    EXPECT_LT((zoh - rk4).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + rk4.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\nzoh " << zoh.transpose() << "\nrk4 " << rk4.transpose();
  }
  // A lightly damped oscillator with a held force, in the drone's 6-state layout.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A.topRightCorner(3, 3).setIdentity();
  A.bottomLeftCorner(3, 3) = -4.0 * Eigen::MatrixXd::Identity(3, 3);
  A.bottomRightCorner(3, 3) = -0.3 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd B = LinearizeAtHover(QuadrotorParams{}).B;
  const DiscreteLinearModel d = DiscretizeZeroOrderHold({A, B}, 0.5);
  Eigen::VectorXd x0(6);
  x0 << 0.1, -0.2, 0.3, 0.0, 0.5, -0.1;
  const Eigen::Vector3d u(0.01, -0.05, 0.1);
  const Eigen::VectorXd rk4 = IntegrateRk4(A, B, x0, u, 0.5, 5000);
  EXPECT_LT((d.A_d * x0 + d.B_d * u - rk4).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(LinearModelTest, PredictLinearIsTheAffineStep) {
  const DiscreteLinearModel d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  State x;
  x << 0.1, 0.2, 0.3, 1.0, -1.0, 0.5;
  const Eigen::Vector3d du(0.01, 0.1, -0.1);
  const State next = PredictLinear(d, x, du);
  // Position: p + v dt + B_v du dt²/2; velocity: v + B_v du dt.
  const double dt = 0.02, g = 9.81, m = 0.032;
  const Eigen::Vector3d a(g * du(2), -g * du(1), du(0) / m);
  EXPECT_LT((next.head<3>() - (x.head<3>() + x.tail<3>() * dt + a * dt * dt / 2)).norm(), 1e-15);
  EXPECT_LT((next.tail<3>() - (x.tail<3>() + a * dt)).norm(), 1e-14);
}

TEST(LinearModelTest, DisturbanceOfALinearTransitionIsZero) {
  const DiscreteLinearModel d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    State x;
    for (int i = 0; i < 6; ++i) x(i) = uni(rng);
    const Eigen::Vector3d du(0.1 * uni(rng), 0.3 * uni(rng), 0.3 * uni(rng));
    const State w = DisturbanceFromTransition(d, x, du, PredictLinear(d, x, du));
    EXPECT_LT(w.cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(LinearModelTest, DisturbanceRecoversAnInjectedDisturbance) {
  const DiscreteLinearModel d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    State x, w_true;
    for (int i = 0; i < 6; ++i) x(i) = uni(rng);
    for (int i = 0; i < 6; ++i) w_true(i) = 0.05 * uni(rng);
    const Eigen::Vector3d du(0.1 * uni(rng), 0.3 * uni(rng), 0.3 * uni(rng));
    const State x_next = d.A_d * x + d.B_d * du + w_true;
    EXPECT_LT((DisturbanceFromTransition(d, x, du, x_next) - w_true).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(LinearModelTest, LinearizeThrowsOnInvalidParams) {
  QuadrotorParams p;
  p.gravity_mps2 = 0.0;
  EXPECT_THROW(LinearizeAtHover(p), std::invalid_argument);
  EXPECT_THROW(DiscretizeHoverModel(p, 0.02), std::invalid_argument);
}

TEST(LinearModelTest, DiscretizeThrowsOnBadSampleTime) {
  const ContinuousLinearModel c = LinearizeAtHover(QuadrotorParams{});
  EXPECT_THROW(DiscretizeZeroOrderHold(c, 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(c, -0.02), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(c, kNaN), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(c, kInf), std::invalid_argument);
}

TEST(LinearModelTest, DiscretizeThrowsOnDimensionMismatch) {
  const ContinuousLinearModel c = LinearizeAtHover(QuadrotorParams{});
  EXPECT_THROW(DiscretizeZeroOrderHold({Eigen::MatrixXd::Zero(6, 5), c.B}, 0.02),
               std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold({Eigen::MatrixXd(), Eigen::MatrixXd()}, 0.02),
               std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold({c.A, Eigen::MatrixXd::Zero(5, 3)}, 0.02),
               std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold({c.A, Eigen::MatrixXd::Zero(6, 0)}, 0.02),
               std::invalid_argument);
}

TEST(LinearModelTest, DiscretizeThrowsOnNonFiniteMatrices) {
  ContinuousLinearModel c = LinearizeAtHover(QuadrotorParams{});
  c.A(2, 1) = kNaN;
  EXPECT_THROW(DiscretizeZeroOrderHold(c, 0.02), std::invalid_argument);
  c = LinearizeAtHover(QuadrotorParams{});
  c.B(0, 0) = kInf;
  EXPECT_THROW(DiscretizeZeroOrderHold(c, 0.02), std::invalid_argument);
}

TEST(LinearModelTest, DiscretizeThrowsOnOverflow) {
  const ContinuousLinearModel c{Eigen::MatrixXd::Constant(1, 1, 1000.0),
                                Eigen::MatrixXd::Constant(1, 1, 1.0)};
  EXPECT_THROW(DiscretizeZeroOrderHold(c, 1.0), std::invalid_argument);  // e^1000
}

TEST(LinearModelTest, PredictAndDisturbanceThrowOnWrongModelShape) {
  DiscreteLinearModel d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  d.A_d = Eigen::MatrixXd::Identity(5, 5);
  EXPECT_THROW(PredictLinear(d, State::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, State::Zero(), Eigen::Vector3d::Zero(), State::Zero()),
               std::invalid_argument);
  d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  d.B_d = Eigen::MatrixXd::Zero(6, 2);
  EXPECT_THROW(PredictLinear(d, State::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, State::Zero(), Eigen::Vector3d::Zero(), State::Zero()),
               std::invalid_argument);
}

TEST(LinearModelTest, PredictAndDisturbanceThrowOnNonFiniteEntries) {
  DiscreteLinearModel d = DiscretizeHoverModel(QuadrotorParams{}, 0.02);
  State bad = State::Zero();
  bad(3) = kNaN;
  const Eigen::Vector3d bad_u(0.0, kInf, 0.0);
  const Eigen::Vector3d du = Eigen::Vector3d::Zero();
  EXPECT_THROW(PredictLinear(d, bad, du), std::invalid_argument);
  EXPECT_THROW(PredictLinear(d, State::Zero(), bad_u), std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, bad, du, State::Zero()), std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, State::Zero(), bad_u, State::Zero()),
               std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, State::Zero(), du, bad), std::invalid_argument);
  d.A_d(0, 0) = kNaN;
  EXPECT_THROW(PredictLinear(d, State::Zero(), du), std::invalid_argument);
  EXPECT_THROW(DisturbanceFromTransition(d, State::Zero(), du, State::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::dynamics
