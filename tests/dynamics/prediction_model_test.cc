// The prediction model with the attitude lag (dynamics/prediction_model.h): its exact discretization against the
// closed-form solution of the lag, its limits, and the maps between the paper state and the model state.
#include "dynamics/prediction_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skyshield::dynamics {
namespace {

constexpr double kDt = 0.02;

PredictionModelConfig Lag(double tau) {
  PredictionModelConfig c;
  c.kind = PlantModelKind::kAttitudeLag;
  c.attitude_time_constant_s = tau;
  c.attitude_disturbance_rad = 0.002;
  return c;
}

// θ(t) = a(t) θ₀ + (1 − a(t)) θ_c with a(t) = e^{−t/τ}; v̇_x = g θ and ṗ_x = v_x, integrated by hand:
//   v(dt) = v₀ + g [τ(1 − a) θ₀ + (dt − τ(1 − a)) θ_c],
//   p(dt) = p₀ + v₀ dt + g [τ(dt − τ(1 − a)) θ₀ + (dt²/2 − τ dt + τ²(1 − a)) θ_c].
TEST(PredictionModelTest, AttitudeLagDiscretizationMatchesTheClosedForm) {
  const QuadrotorParams p;
  const double tau = 0.05, g = p.gravity_mps2;
  const PredictionModel model(Lag(tau), p, kDt);
  ASSERT_EQ(model.state_dim(), 8);
  const Eigen::MatrixXd& A = model.discrete().A_d;
  const Eigen::MatrixXd& B = model.discrete().B_d;
  const double a = std::exp(-kDt / tau), one_minus_a = 1.0 - a;
  EXPECT_NEAR(A(kLagPitchStateIndex, kLagPitchStateIndex), a, 1e-14);
  EXPECT_NEAR(B(kLagPitchStateIndex, kPitchIndex), one_minus_a, 1e-14);
  EXPECT_NEAR(A(3, kLagPitchStateIndex), g * tau * one_minus_a, 1e-13);
  EXPECT_NEAR(B(3, kPitchIndex), g * (kDt - tau * one_minus_a), 1e-13);
  EXPECT_NEAR(A(0, kLagPitchStateIndex), g * tau * (kDt - tau * one_minus_a), 1e-13);
  EXPECT_NEAR(B(0, kPitchIndex), g * (kDt * kDt / 2 - tau * kDt + tau * tau * one_minus_a), 1e-13);
  // Roll drives v_y with the opposite sign (paper §IV-A: ∂v̇_y/∂φ = −g).
  EXPECT_NEAR(A(4, kLagRollStateIndex), -g * tau * one_minus_a, 1e-13);
  EXPECT_NEAR(A(kLagRollStateIndex, kLagRollStateIndex), a, 1e-14);
  EXPECT_NEAR(B(kLagRollStateIndex, kRollIndex), one_minus_a, 1e-14);
  // Thrust acts at once, as in the paper's model.
  EXPECT_NEAR(B(5, kThrustIndex), kDt / p.mass_kg, 1e-13);
  EXPECT_NEAR(B(2, kThrustIndex), kDt * kDt / (2 * p.mass_kg), 1e-13);
  // The attitude acts on nothing else.
  EXPECT_EQ(A(5, kLagPitchStateIndex), 0.0);
  EXPECT_EQ(A(1, kLagPitchStateIndex), 0.0);
  EXPECT_EQ(A(0, kLagRollStateIndex), 0.0);
}

TEST(PredictionModelTest, AFastLagTendsToThePapersModel) {
  const QuadrotorParams p;
  const PredictionModel paper(PredictionModelConfig{}, p, kDt);
  const PredictionModel fast(Lag(1e-5), p, kDt);
  ASSERT_EQ(paper.state_dim(), 6);
  EXPECT_LT((fast.discrete().A_d.topLeftCorner<6, 6>() - paper.discrete().A_d).cwiseAbs().maxCoeff(), 1e-12);
  // The input's effect is delayed by τ: B_d differs by about g τ.
  EXPECT_LT((fast.discrete().B_d.topRows<6>() - paper.discrete().B_d).cwiseAbs().maxCoeff(), 2.0 * p.gravity_mps2 * 1e-5);
}

TEST(PredictionModelTest, StateOfPlacesPitchAndRollWhereTheyAct) {
  const PredictionModel model(Lag(0.05), QuadrotorParams{}, kDt);
  State x;
  x << 1, 2, 3, 4, 5, 6;
  const Eigen::VectorXd z = model.StateOf(x, Eigen::Vector3d(0.1, -0.2, 0.3));  // roll, pitch, yaw
  ASSERT_EQ(z.size(), 8);
  EXPECT_EQ(z.head<6>(), x);
  EXPECT_EQ(z(kLagPitchStateIndex), -0.2);
  EXPECT_EQ(z(kLagRollStateIndex), 0.1);
  // A positive pitch accelerates +x, a positive roll −y (the simulator's and the paper's convention).
  const Eigen::VectorXd next = model.discrete().A_d * z;
  const Eigen::VectorXd level = model.discrete().A_d * model.StateOf(x, Eigen::Vector3d::Zero());
  EXPECT_LT(next(3), level(3));  // pitch −0.2: slower in x
  EXPECT_LT(next(4), level(4));  // roll +0.1: slower in y
  EXPECT_EQ(model.GoalOf(x).tail<2>(), Eigen::Vector2d::Zero());
  // The paper's model passes the state through.
  const PredictionModel paper(PredictionModelConfig{}, QuadrotorParams{}, kDt);
  EXPECT_EQ(paper.StateOf(x, Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::VectorXd(x));
}

TEST(PredictionModelTest, ATransitionOfTheModelHasNoDisturbance) {
  const PredictionModel model(Lag(0.08), QuadrotorParams{}, kDt);
  Eigen::VectorXd x(8);
  x << 0.1, 0.2, 0.5, 0.3, -0.1, 0.05, 0.04, -0.03;
  const Eigen::Vector3d du(0.01, -0.02, 0.05);
  const Eigen::VectorXd next = model.discrete().A_d * x + model.discrete().B_d * du;
  EXPECT_LT(model.Disturbance(x, du, next).norm(), 1e-15);
  Eigen::VectorXd bumped = next;
  bumped(kLagRollStateIndex) += 1e-3;
  EXPECT_NEAR(model.Disturbance(x, du, bumped)(kLagRollStateIndex), 1e-3, 1e-15);
  EXPECT_THROW(model.Disturbance(x.head<6>(), du, next), std::invalid_argument);
  Eigen::VectorXd bad = next;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model.Disturbance(x, du, bad), std::invalid_argument);
}

TEST(PredictionModelTest, TargetAndDisturbanceBoxesGainTheAttitudeStates) {
  const QuadrotorParams p;
  const PredictionModel model(Lag(0.05), p, kDt);
  Eigen::VectorXd t6(6);
  t6 << 0.075, 0.075, 0.075, 0.1, 0.1, 0.1;
  const Eigen::VectorXd t = model.TargetHalfWidths(t6);
  ASSERT_EQ(t.size(), 8);
  EXPECT_EQ(t.head<6>(), t6);
  EXPECT_EQ(t(6), 2 * p.max_tilt_rad);
  EXPECT_EQ(t(7), 2 * p.max_tilt_rad);
  EXPECT_THROW(model.TargetHalfWidths(t6.head<5>()), std::invalid_argument);
  Eigen::VectorXd lo, hi;
  model.ExtendDisturbanceBox(-t6, t6, &lo, &hi);
  ASSERT_EQ(lo.size(), 8);
  EXPECT_EQ(hi.head<6>(), t6);
  EXPECT_EQ(lo(6), -0.002);
  EXPECT_EQ(hi(7), 0.002);
}

TEST(PredictionModelTest, RejectsBadConfiguration) {
  const QuadrotorParams p;
  EXPECT_THROW(PredictionModel(Lag(0.0), p, kDt), std::invalid_argument);
  EXPECT_THROW(PredictionModel(Lag(std::numeric_limits<double>::quiet_NaN()), p, kDt), std::invalid_argument);
  PredictionModelConfig c = Lag(0.05);
  c.attitude_disturbance_rad = -1e-3;
  EXPECT_THROW(PredictionModel(c, p, kDt), std::invalid_argument);
  c = Lag(0.05);
  c.kind = static_cast<PlantModelKind>(7);
  EXPECT_THROW(PredictionModel(c, p, kDt), std::invalid_argument);
  EXPECT_THROW(PredictionModel(Lag(0.05), p, 0.0), std::invalid_argument);
  EXPECT_STREQ(PlantModelKindName(PlantModelKind::kAttitudeLag), "attitude_lag");
}

}  // namespace
}  // namespace skyshield::dynamics
