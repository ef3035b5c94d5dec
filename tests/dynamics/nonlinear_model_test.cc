#include "dynamics/nonlinear_model.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "dynamics/linear_model.h"

namespace skyshield::dynamics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

State HoverState(double x, double y, double z) {
  State s = State::Zero();
  s.head<3>() << x, y, z;
  return s;
}

TEST(NonlinearModelTest, HoverIsAnEquilibriumAtAnyPositionAndYaw) {
  const QuadrotorParams p;
  for (double yaw : {0.0, 0.7, -2.5, 3.1}) {
    const State x_dot = NonlinearDerivative(p, HoverState(1.0, -2.0, 0.5), p.HoverInput(), yaw);
    EXPECT_LT(x_dot.cwiseAbs().maxCoeff(), 1e-15) << "yaw " << yaw << ": " << x_dot.transpose();
  }
}

TEST(NonlinearModelTest, PositionDerivativeIsVelocity) {
  const QuadrotorParams p;
  State x;
  x << 0.1, 0.2, 0.3, -0.4, 0.5, -0.6;
  const State x_dot = NonlinearDerivative(p, x, Input(0.2, 0.1, -0.2), 0.3);
  EXPECT_EQ(x_dot.head<3>(), x.tail<3>());
}

TEST(NonlinearModelTest, AccelerationIsThrustAlongBodyZOfZyxRotation) {
  // Independent construction of R = R_z(ψ) R_y(θ) R_x(φ) with Eigen's AngleAxis.
  const QuadrotorParams p;
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  std::uniform_real_distribution<double> thrust(0.0, p.thrust_max_n);
  for (int trial = 0; trial < 200; ++trial) {
    const Input u(thrust(rng), angle(rng), angle(rng));
    const double yaw = 2.5 * angle(rng);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(u(2), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(u(1), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d expected =
        u(0) / p.mass_kg * R.col(2) - p.gravity_mps2 * Eigen::Vector3d::UnitZ();
    const State x_dot = NonlinearDerivative(p, State::Zero(), u, yaw);
    EXPECT_LT((x_dot.tail<3>() - expected).cwiseAbs().maxCoeff(), 1e-12) << trial;
  }
}

TEST(NonlinearModelTest, PositivePitchAcceleratesAlongPlusXPositiveRollAlongMinusY) {
  // The sign convention that the paper's B (B(3,2) = g, B(4,1) = −g) encodes.
  const QuadrotorParams p;
  const double hover = p.HoverThrustN();
  EXPECT_GT(NonlinearDerivative(p, State::Zero(), Input(hover, 0.0, 0.1))(3), 0.0);
  EXPECT_LT(NonlinearDerivative(p, State::Zero(), Input(hover, 0.1, 0.0))(4), 0.0);
}

TEST(NonlinearModelTest, CentralDifferenceJacobianAtHoverEqualsLinearization) {
  const QuadrotorParams p;
  const ContinuousLinearModel lin = LinearizeAtHover(p);
  const State x0 = HoverState(0.3, -0.2, 1.0);
  const Input u0 = p.HoverInput();
  const double h = 1e-6;
  Eigen::MatrixXd A_fd(6, 6), B_fd(6, 3);
  for (int j = 0; j < 6; ++j) {
    State dx = State::Zero();
    dx(j) = h;
    A_fd.col(j) =
        (NonlinearDerivative(p, x0 + dx, u0) - NonlinearDerivative(p, x0 - dx, u0)) / (2.0 * h);
  }
  for (int j = 0; j < 3; ++j) {
    Input du = Input::Zero();
    du(j) = h;
    B_fd.col(j) =
        (NonlinearDerivative(p, x0, u0 + du) - NonlinearDerivative(p, x0, u0 - du)) / (2.0 * h);
  }
  EXPECT_LT((A_fd - lin.A).cwiseAbs().maxCoeff(), 1e-8) << A_fd;
  EXPECT_LT((B_fd - lin.B).cwiseAbs().maxCoeff(), 1e-6) << B_fd;
  // The paper's entries, explicitly.
  EXPECT_NEAR(B_fd(3, 2), p.gravity_mps2, 1e-6);
  EXPECT_NEAR(B_fd(4, 1), -p.gravity_mps2, 1e-6);
  EXPECT_NEAR(B_fd(5, 0), 1.0 / p.mass_kg, 1e-6);
}

TEST(NonlinearModelTest, ThrowsOnInvalidParams) {
  QuadrotorParams p;
  p.mass_kg = -1.0;
  EXPECT_THROW(NonlinearDerivative(p, State::Zero(), Input(0.3, 0.0, 0.0)), std::invalid_argument);
}

TEST(NonlinearModelTest, ThrowsOnNonFiniteArguments) {
  const QuadrotorParams p;
  State x = State::Zero();
  x(4) = kNaN;
  EXPECT_THROW(NonlinearDerivative(p, x, p.HoverInput()), std::invalid_argument);
  Input u = p.HoverInput();
  u(2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(NonlinearDerivative(p, State::Zero(), u), std::invalid_argument);
  EXPECT_THROW(NonlinearDerivative(p, State::Zero(), p.HoverInput(), kNaN), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::dynamics
