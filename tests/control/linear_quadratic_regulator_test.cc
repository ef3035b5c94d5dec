#include "control/linear_quadratic_regulator.h"

#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "control/discrete_algebraic_riccati_equation.h"
#include "dynamics/linear_model.h"

namespace skyshield::control {
namespace {

using Eigen::MatrixXd;

double SpectralRadius(const MatrixXd& M) {
  return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

// Σ_{t<steps} xᵀ Q x + uᵀ R u along x_{t+1} = A x + B u, u = −K x.
double SimulatedCost(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                     const MatrixXd& K, Eigen::VectorXd x, int steps) {
  double cost = 0.0;
  for (int t = 0; t < steps; ++t) {
    const Eigen::VectorXd u = -K * x;
    cost += x.dot(Q * x) + u.dot(R * u);
    x = A * x + B * u;
  }
  return cost;
}

TEST(LinearQuadraticRegulatorTest, GainIsTheRiccatiFormula) {
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeHoverModel({}, 0.02);
  const MatrixXd Q = MatrixXd::Identity(6, 6);
  const MatrixXd R = MatrixXd::Identity(3, 3) * 0.1;
  const LqrResult lqr = DiscreteTimeLinearQuadraticRegulator(d.A_d, d.B_d, Q, R);
  EXPECT_EQ(lqr.S, DiscreteAlgebraicRiccatiEquation(d.A_d, d.B_d, Q, R));
  const MatrixXd K = (R + d.B_d.transpose() * lqr.S * d.B_d)
                         .partialPivLu()
                         .solve(d.B_d.transpose() * lqr.S * d.A_d);
  EXPECT_LE((lqr.K - K).norm(), 1e-12 * K.norm());
  EXPECT_EQ(lqr.K.rows(), 3);
  EXPECT_EQ(lqr.K.cols(), 6);
}

TEST(LinearQuadraticRegulatorTest, DroneClosedLoopIsSchurStable) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> log_weight(-3.0, 3.0);
  for (double dt : {0.005, 0.02, 0.05, 0.1}) {
    const dynamics::DiscreteLinearModel d = dynamics::DiscretizeHoverModel({}, dt);
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd q(6), r(3);
      for (int i = 0; i < 6; ++i) q(i) = std::pow(10.0, log_weight(rng));
      for (int i = 0; i < 3; ++i) r(i) = std::pow(10.0, log_weight(rng));
      const LqrResult lqr = DiscreteTimeLinearQuadraticRegulator(
          d.A_d, d.B_d, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix());
      EXPECT_LT(SpectralRadius(d.A_d - d.B_d * lqr.K), 1.0) << "dt " << dt << " trial " << trial;
    }
  }
}

TEST(LinearQuadraticRegulatorTest, CostToGoEqualsSimulatedCostAndIsMinimal) {
  // J(x₀) = x₀ᵀ S x₀ for the optimal gain; any perturbed stabilizing gain costs more.
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeHoverModel({}, 0.02);
  const MatrixXd Q = Eigen::VectorXd::LinSpaced(6, 1.0, 6.0).asDiagonal();
  const MatrixXd R = Eigen::Vector3d(50.0, 2.0, 3.0).asDiagonal();
  const LqrResult lqr = DiscreteTimeLinearQuadraticRegulator(d.A_d, d.B_d, Q, R);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x0(6);
    for (int i = 0; i < 6; ++i) x0(i) = normal(rng);
    const double optimal = SimulatedCost(d.A_d, d.B_d, Q, R, lqr.K, x0, 20000);
    EXPECT_NEAR(optimal, x0.dot(lqr.S * x0), 1e-9 * optimal) << trial;
    MatrixXd K_perturbed = lqr.K;
    for (int i = 0; i < K_perturbed.size(); ++i) K_perturbed.data()[i] *= 1.0 + 0.05 * normal(rng);
    ASSERT_LT(SpectralRadius(d.A_d - d.B_d * K_perturbed), 1.0);
    EXPECT_GT(SimulatedCost(d.A_d, d.B_d, Q, R, K_perturbed, x0, 20000), optimal) << trial;
  }
}

TEST(LinearQuadraticRegulatorTest, ThrowsAsTheRiccatiSolver) {
  const MatrixXd A = (MatrixXd(2, 2) << 1.0, 0.1, 0.0, 1.0).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0.005, 0.1).finished();
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  EXPECT_NO_THROW(DiscreteTimeLinearQuadraticRegulator(A, B, Q, R));
  EXPECT_THROW(DiscreteTimeLinearQuadraticRegulator(A, MatrixXd::Identity(3, 1), Q, R),
               std::invalid_argument);  // shape
  MatrixXd A_nan = A;
  A_nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DiscreteTimeLinearQuadraticRegulator(A_nan, B, Q, R), std::invalid_argument);
  EXPECT_THROW(DiscreteTimeLinearQuadraticRegulator(A, B, -Q, R), std::invalid_argument);
  EXPECT_THROW(DiscreteTimeLinearQuadraticRegulator(A, B, Q, -R), std::invalid_argument);
  const MatrixXd A_unstable = MatrixXd::Identity(2, 2) * 1.5;
  EXPECT_THROW(DiscreteTimeLinearQuadraticRegulator(A_unstable, B, Q, R),
               std::invalid_argument);  // 1.5 I with one input: not stabilizable
}

}  // namespace
}  // namespace skyshield::control
